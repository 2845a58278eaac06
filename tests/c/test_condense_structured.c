/* test_condense.c with the structured QP (mrs_qps.inc) for a team whose robots have their own
 * number of speeds (robot 0 one, robot 1 two): the condensed model, the QP's Hessian and rows,
 * and the plans against the brute force. */
#define CONDENSE_OWN_SPEEDS
#define CONDENSE_STRUCTURED
#define CONDENSE_NAME "test_condense_structured"
#include "test_condense.c"
