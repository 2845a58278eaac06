#include "paper_experiment_status.h"

const char *paper_experiment_status_string(int status)
{
    switch (status) {
    case PAPER_EXPERIMENT_OK: return "ok";
    case PAPER_EXPERIMENT_QP_INFEASIBLE: return "QP infeasible";
    case PAPER_EXPERIMENT_QP_MAX_ITER: return "QP iteration limit reached";
    case PAPER_EXPERIMENT_QP_NOT_CONVEX: return "QP Hessian not positive definite";
    case PAPER_EXPERIMENT_QP_BAD_INPUT: return "QP data missing or not finite";
    case PAPER_EXPERIMENT_NOT_POSITIVE_DEFINITE: return "matrix not positive definite";
    case PAPER_EXPERIMENT_NOT_FINITE: return "value not finite";
    case PAPER_EXPERIMENT_DIVERGED: return "state blew up (last good state restored)";
    case PAPER_EXPERIMENT_NOT_PREPARED: return "not prepared";
    case PAPER_EXPERIMENT_NOT_CONVERGED: return "not converged";
    case PAPER_EXPERIMENT_NOT_STARTED: return "estimator not started";
    case PAPER_EXPERIMENT_NOT_INITIALIZED: return "controller not initialised";
    case PAPER_EXPERIMENT_CAPPED: return "stopped at the iteration cap (best safe answer)";
    case PAPER_EXPERIMENT_DEGRADED: return "degraded: an uncertain robot stands still (safe answer)";
    case PAPER_EXPERIMENT_BAD_ARGUMENT: return "argument out of range";
    case PAPER_EXPERIMENT_NULL_ARGUMENT: return "NULL argument not allowed";
    case PAPER_EXPERIMENT_OUT_OF_RANGE: return "value outside its physical range";
    default: return "unknown status";
    }
}
