#include "twenty_crossing_status.h"

const char *twenty_crossing_status_string(int status)
{
    switch (status) {
    case TWENTY_CROSSING_OK: return "ok";
    case TWENTY_CROSSING_QP_INFEASIBLE: return "QP infeasible";
    case TWENTY_CROSSING_QP_MAX_ITER: return "QP iteration limit reached";
    case TWENTY_CROSSING_QP_NOT_CONVEX: return "QP Hessian not positive definite";
    case TWENTY_CROSSING_QP_BAD_INPUT: return "QP data missing or not finite";
    case TWENTY_CROSSING_NOT_POSITIVE_DEFINITE: return "matrix not positive definite";
    case TWENTY_CROSSING_NOT_FINITE: return "value not finite";
    case TWENTY_CROSSING_DIVERGED: return "state blew up (last good state restored)";
    case TWENTY_CROSSING_NOT_PREPARED: return "not prepared";
    case TWENTY_CROSSING_NOT_CONVERGED: return "not converged";
    case TWENTY_CROSSING_NOT_STARTED: return "estimator not started";
    case TWENTY_CROSSING_NOT_INITIALIZED: return "controller not initialised";
    case TWENTY_CROSSING_CAPPED: return "stopped at the iteration cap (best safe answer)";
    case TWENTY_CROSSING_DEGRADED: return "degraded: an uncertain robot stands still (safe answer)";
    case TWENTY_CROSSING_BAD_ARGUMENT: return "argument out of range";
    case TWENTY_CROSSING_NULL_ARGUMENT: return "NULL argument not allowed";
    case TWENTY_CROSSING_OUT_OF_RANGE: return "value outside its physical range";
    default: return "unknown status";
    }
}
