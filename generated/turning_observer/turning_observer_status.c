#include "turning_observer_status.h"

const char *turning_observer_status_string(int status)
{
    switch (status) {
    case TURNING_OBSERVER_OK: return "ok";
    case TURNING_OBSERVER_QP_INFEASIBLE: return "QP infeasible";
    case TURNING_OBSERVER_QP_MAX_ITER: return "QP iteration limit reached";
    case TURNING_OBSERVER_QP_NOT_CONVEX: return "QP Hessian not positive definite";
    case TURNING_OBSERVER_QP_BAD_INPUT: return "QP data missing or not finite";
    case TURNING_OBSERVER_NOT_POSITIVE_DEFINITE: return "matrix not positive definite";
    case TURNING_OBSERVER_NOT_FINITE: return "value not finite";
    case TURNING_OBSERVER_DIVERGED: return "state blew up (last good state restored)";
    case TURNING_OBSERVER_NOT_PREPARED: return "not prepared";
    case TURNING_OBSERVER_NOT_CONVERGED: return "not converged";
    case TURNING_OBSERVER_NOT_STARTED: return "estimator not started";
    case TURNING_OBSERVER_NOT_INITIALIZED: return "controller not initialised";
    case TURNING_OBSERVER_CAPPED: return "stopped at the iteration cap (best safe answer)";
    case TURNING_OBSERVER_DEGRADED: return "degraded: an uncertain robot stands still (safe answer)";
    case TURNING_OBSERVER_BAD_ARGUMENT: return "argument out of range";
    case TURNING_OBSERVER_NULL_ARGUMENT: return "NULL argument not allowed";
    case TURNING_OBSERVER_OUT_OF_RANGE: return "value outside its physical range";
    default: return "unknown status";
    }
}
