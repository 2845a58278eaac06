/* What the example program needs of a bare-metal board, in place of a hosted C library: formatted
 * output, the command line, the exit status and the memory it used. Linked only into the example
 * program of a bare-metal target (`make TARGET=cortex-m7`), never into the library.
 *
 *   board_cortexm.c      start-up of an Arm Cortex-M (vector table, .data copied, .bss zeroed,
 *                        FPU on, the stack painted), main(argc, argv), faults, the RAM report
 *   board_semihosting.c  the debugger's channel (Arm semihosting: QEMU's -semihosting, or a probe):
 *                        output, command line, exit status
 *   board_format.c       printf-style formatting without a heap: the digits of glibc's printf
 *
 * Usage (main.c does this):
 *     char line[256];
 *     board_format(line, sizeof line, "%s %.17g\n", "x", x);
 *     board_write(line);
 * and returns from main: the start-up passes its status to board_exit(). */
#ifndef BOARD_H
#define BOARD_H

#include <stdarg.h>
#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* snprintf's contract (always NUL-terminated, returns the length it wanted) for the conversions
 * d i u c s f F e E g G % with the flags - + space 0, a width and a precision (numbers or *),
 * the length modifiers h l ll z; a double is converted exactly and rounded to nearest, ties to
 * even, so the digits are those of glibc's printf. Anything else is copied as it stands. */
int board_vformat(char *buf, size_t size, const char *format, va_list ap);
int board_format(char *buf, size_t size, const char *format, ...);

/* Text to the board's console (semihosting SYS_WRITE0). */
void board_write(const char *text);

/* The program's command line from the debugger (semihosting SYS_GET_CMDLINE; QEMU: the kernel's
 * file name, then the words of -append): argc, and argv pointing into static storage. */
int board_command_line(char ***argv);

/* Ends the program with this status (semihosting SYS_EXIT_EXTENDED: QEMU exits with it). */
void board_exit(int status);

/* Bytes of RAM in use: .data + .bss (static storage), and the most of the stack ever used (the
 * painted words overwritten since the start), of the stack's size. */
size_t board_static_bytes(void);
size_t board_stack_used(void);
size_t board_stack_size(void);

#ifdef __cplusplus
}
#endif

#endif
