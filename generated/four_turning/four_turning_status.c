#include "four_turning_status.h"

const char *four_turning_status_string(int status)
{
    switch (status) {
    case FOUR_TURNING_OK: return "ok";
    case FOUR_TURNING_QP_INFEASIBLE: return "QP infeasible";
    case FOUR_TURNING_QP_MAX_ITER: return "QP iteration limit reached";
    case FOUR_TURNING_QP_NOT_CONVEX: return "QP Hessian not positive definite";
    case FOUR_TURNING_QP_BAD_INPUT: return "QP data missing or not finite";
    case FOUR_TURNING_NOT_POSITIVE_DEFINITE: return "matrix not positive definite";
    case FOUR_TURNING_NOT_FINITE: return "value not finite";
    case FOUR_TURNING_DIVERGED: return "state blew up (last good state restored)";
    case FOUR_TURNING_NOT_PREPARED: return "not prepared";
    case FOUR_TURNING_NOT_CONVERGED: return "not converged";
    case FOUR_TURNING_NOT_STARTED: return "estimator not started";
    case FOUR_TURNING_NOT_INITIALIZED: return "controller not initialised";
    case FOUR_TURNING_CAPPED: return "stopped at the iteration cap (best safe answer)";
    case FOUR_TURNING_DEGRADED: return "degraded: an uncertain robot stands still (safe answer)";
    case FOUR_TURNING_BAD_ARGUMENT: return "argument out of range";
    case FOUR_TURNING_NULL_ARGUMENT: return "NULL argument not allowed";
    case FOUR_TURNING_OUT_OF_RANGE: return "value outside its physical range";
    default: return "unknown status";
    }
}
