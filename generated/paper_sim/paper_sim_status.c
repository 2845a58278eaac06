#include "paper_sim_status.h"

const char *paper_sim_status_string(int status)
{
    switch (status) {
    case PAPER_SIM_OK: return "ok";
    case PAPER_SIM_QP_INFEASIBLE: return "QP infeasible";
    case PAPER_SIM_QP_MAX_ITER: return "QP iteration limit reached";
    case PAPER_SIM_QP_NOT_CONVEX: return "QP Hessian not positive definite";
    case PAPER_SIM_QP_BAD_INPUT: return "QP data missing or not finite";
    case PAPER_SIM_NOT_POSITIVE_DEFINITE: return "matrix not positive definite";
    case PAPER_SIM_NOT_FINITE: return "value not finite";
    case PAPER_SIM_DIVERGED: return "state blew up (last good state restored)";
    case PAPER_SIM_NOT_PREPARED: return "not prepared";
    case PAPER_SIM_NOT_CONVERGED: return "not converged";
    case PAPER_SIM_NOT_STARTED: return "estimator not started";
    case PAPER_SIM_NOT_INITIALIZED: return "controller not initialised";
    case PAPER_SIM_CAPPED: return "stopped at the iteration cap (best safe answer)";
    case PAPER_SIM_DEGRADED: return "degraded: an uncertain robot stands still (safe answer)";
    case PAPER_SIM_BAD_ARGUMENT: return "argument out of range";
    case PAPER_SIM_NULL_ARGUMENT: return "NULL argument not allowed";
    case PAPER_SIM_OUT_OF_RANGE: return "value outside its physical range";
    default: return "unknown status";
    }
}
