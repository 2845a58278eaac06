#include "mrs_status.h"

const char *mrs_status_string(int status)
{
    switch (status) {
    case MRS_OK: return "ok";
    case MRS_QP_INFEASIBLE: return "QP infeasible";
    case MRS_QP_MAX_ITER: return "QP iteration limit reached";
    case MRS_QP_NOT_CONVEX: return "QP Hessian not positive definite";
    case MRS_QP_BAD_INPUT: return "QP data missing or not finite";
    case MRS_NOT_POSITIVE_DEFINITE: return "matrix not positive definite";
    case MRS_NOT_FINITE: return "value not finite";
    case MRS_DIVERGED: return "state blew up (last good state restored)";
    case MRS_NOT_PREPARED: return "not prepared";
    case MRS_NOT_CONVERGED: return "not converged";
    case MRS_NOT_STARTED: return "estimator not started";
    case MRS_NOT_INITIALIZED: return "controller not initialised";
    case MRS_CAPPED: return "stopped at the iteration cap (best safe answer)";
    case MRS_DEGRADED: return "degraded: an uncertain robot stands still (safe answer)";
    case MRS_BAD_ARGUMENT: return "argument out of range";
    case MRS_NULL_ARGUMENT: return "NULL argument not allowed";
    case MRS_OUT_OF_RANGE: return "value outside its physical range";
    default: return "unknown status";
    }
}
