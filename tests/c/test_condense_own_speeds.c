/* test_condense.c for a team whose robots have their own number of speeds (robot 0 one, robot 1
 * two): the condensing, the dense QP's blocks and the plan's controls against the brute force. */
#define CONDENSE_OWN_SPEEDS
#define CONDENSE_NAME "test_condense_own_speeds"
#include "test_condense.c"
