#include "mhe_vs_ekf_status.h"

const char *mhe_vs_ekf_status_string(int status)
{
    switch (status) {
    case MHE_VS_EKF_OK: return "ok";
    case MHE_VS_EKF_QP_INFEASIBLE: return "QP infeasible";
    case MHE_VS_EKF_QP_MAX_ITER: return "QP iteration limit reached";
    case MHE_VS_EKF_QP_NOT_CONVEX: return "QP Hessian not positive definite";
    case MHE_VS_EKF_QP_BAD_INPUT: return "QP data missing or not finite";
    case MHE_VS_EKF_NOT_POSITIVE_DEFINITE: return "matrix not positive definite";
    case MHE_VS_EKF_NOT_FINITE: return "value not finite";
    case MHE_VS_EKF_DIVERGED: return "state blew up (last good state restored)";
    case MHE_VS_EKF_NOT_PREPARED: return "not prepared";
    case MHE_VS_EKF_NOT_CONVERGED: return "not converged";
    case MHE_VS_EKF_NOT_STARTED: return "estimator not started";
    case MHE_VS_EKF_NOT_INITIALIZED: return "controller not initialised";
    case MHE_VS_EKF_CAPPED: return "stopped at the iteration cap (best safe answer)";
    case MHE_VS_EKF_DEGRADED: return "degraded: an uncertain robot stands still (safe answer)";
    case MHE_VS_EKF_BAD_ARGUMENT: return "argument out of range";
    case MHE_VS_EKF_NULL_ARGUMENT: return "NULL argument not allowed";
    case MHE_VS_EKF_OUT_OF_RANGE: return "value outside its physical range";
    default: return "unknown status";
    }
}
