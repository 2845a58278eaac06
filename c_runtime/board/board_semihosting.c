/* Arm semihosting: the program's console, command line and exit status through the debugger
 * (QEMU's -semihosting, or a debug probe). A call is `bkpt 0xAB` with the operation in r0 and its
 * argument in r1 (Thumb, M profile); it blocks until the debugger has answered. Without a
 * debugger attached the breakpoint faults: a robot's program uses its own console, not this. */
#include "board.h"

#define SYS_WRITE0 0x04
#define SYS_GET_CMDLINE 0x15
#define SYS_EXIT_EXTENDED 0x20
#define ADP_STOPPED_APPLICATION_EXIT 0x20026
#define MAX_ARGS 32

static int semihost(int operation, void *argument)
{
    register int r0 __asm__("r0") = operation;
    register void *r1 __asm__("r1") = argument;
    __asm__ volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
    return r0;
}

void board_write(const char *text)
{
    semihost(SYS_WRITE0, (void *)text);
}

int board_command_line(char ***argv)
{
    static char line[512];
    static char *words[MAX_ARGS + 1];
    struct {
        char *buffer;
        int length;
    } block;
    int argc = 0;
    char *p = line;
    block.buffer = line;
    block.length = (int)sizeof(line) - 1;
    if (semihost(SYS_GET_CMDLINE, &block) != 0) block.length = 0;
    line[block.length > 0 ? block.length : 0] = '\0';
    while (*p && argc < MAX_ARGS) {
        while (*p == ' ') *p++ = '\0';
        if (!*p) break;
        words[argc++] = p;
        while (*p && *p != ' ') ++p;
    }
    if (argc == 0) words[argc++] = line;   /* argv[0] is always there, "" at worst */
    words[argc] = 0;
    *argv = words;
    return argc;
}

void board_exit(int status)
{
    long block[2];
    block[0] = ADP_STOPPED_APPLICATION_EXIT;
    block[1] = status;
    for (;;) semihost(SYS_EXIT_EXTENDED, block);
}
