#include "mixed_team_status.h"

const char *mixed_team_status_string(int status)
{
    switch (status) {
    case MIXED_TEAM_OK: return "ok";
    case MIXED_TEAM_QP_INFEASIBLE: return "QP infeasible";
    case MIXED_TEAM_QP_MAX_ITER: return "QP iteration limit reached";
    case MIXED_TEAM_QP_NOT_CONVEX: return "QP Hessian not positive definite";
    case MIXED_TEAM_QP_BAD_INPUT: return "QP data missing or not finite";
    case MIXED_TEAM_NOT_POSITIVE_DEFINITE: return "matrix not positive definite";
    case MIXED_TEAM_NOT_FINITE: return "value not finite";
    case MIXED_TEAM_DIVERGED: return "state blew up (last good state restored)";
    case MIXED_TEAM_NOT_PREPARED: return "not prepared";
    case MIXED_TEAM_NOT_CONVERGED: return "not converged";
    case MIXED_TEAM_NOT_STARTED: return "estimator not started";
    case MIXED_TEAM_NOT_INITIALIZED: return "controller not initialised";
    case MIXED_TEAM_CAPPED: return "stopped at the iteration cap (best safe answer)";
    case MIXED_TEAM_DEGRADED: return "degraded: an uncertain robot stands still (safe answer)";
    case MIXED_TEAM_BAD_ARGUMENT: return "argument out of range";
    case MIXED_TEAM_NULL_ARGUMENT: return "NULL argument not allowed";
    case MIXED_TEAM_OUT_OF_RANGE: return "value outside its physical range";
    default: return "unknown status";
    }
}
