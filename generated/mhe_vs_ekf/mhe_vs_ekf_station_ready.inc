/* Whether a station's workspace went through init (included by the station's generated source
 * first, so every part of the station refuses a zeroed or garbage workspace the same way). */
#define READY_MAGIC 0x53544e31   /* set by init */

/* MHE_VS_EKF_OK, MHE_VS_EKF_NULL_ARGUMENT, MHE_VS_EKF_NOT_INITIALIZED. */
static int usable(STATION const *st)
{
    if (!st) return MHE_VS_EKF_NULL_ARGUMENT;
    return st->core.ready == READY_MAGIC ? MHE_VS_EKF_OK : MHE_VS_EKF_NOT_INITIALIZED;
}
