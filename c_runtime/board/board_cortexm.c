/* Start-up of an Arm Cortex-M for the example program: the vector table (initial stack pointer,
 * reset and fault handlers), the reset handler (the FPU switched on before any floating-point
 * instruction, .data copied from its load address, .bss zeroed, the stack painted), then
 * main(argc, argv) with the debugger's command line and board_exit(main's status). No heap:
 * nothing here or in the example calls malloc, and the link has no _sbrk, so nothing can.
 *
 * The linker script (board/<target>.ld) gives the symbols: __stack_top, __stack_limit,
 * __data_start, __data_end, __data_load, __bss_start, __bss_end. */
#include <stdint.h>

#include "board.h"

#define CPACR (*(volatile uint32_t *)0xE000ED88u)   /* coprocessor access control */
#define PAINT 0xA5A5A5A5u

extern uint32_t __stack_top[], __stack_limit[];
extern uint32_t __data_start[], __data_end[], __data_load[], __bss_start[], __bss_end[];

int main(int argc, char **argv);
void board_reset(void);
static void fault(void);

/* ARMv7-M: the initial stack pointer, then the 15 system exceptions (no interrupts are used). */
typedef struct {
    uint32_t *stack;
    void (*handler[15])(void);
} vector_table;

__attribute__((section(".vectors"), used)) static const vector_table vectors = {
    __stack_top,
    {board_reset, fault, fault, fault, fault, fault, 0, 0, 0, 0, fault, fault, 0, fault, fault}};

static void fault(void)
{
    board_write("board: fault (a HardFault, MemManage, BusFault or UsageFault exception)\n");
    board_exit(70);
}

void board_reset(void)
{
    uint32_t *p, *q, *sp;
    char **argv;
    int argc;
    CPACR |= 0xFu << 20;                     /* CP10 and CP11: full access to the FPU */
    __asm__ volatile("dsb\n\tisb" ::: "memory");
    for (p = __data_start, q = __data_load; p < __data_end;) *p++ = *q++;
    for (p = __bss_start; p < __bss_end;) *p++ = 0;
    __asm__ volatile("mov %0, sp" : "=r"(sp));
    for (p = __stack_limit; p < sp - 16;) *p++ = PAINT;   /* below this frame */
    argc = board_command_line(&argv);
    board_exit(main(argc, argv));
}

size_t board_static_bytes(void)
{
    return (size_t)((char *)__data_end - (char *)__data_start)
           + (size_t)((char *)__bss_end - (char *)__bss_start);
}

size_t board_stack_size(void)
{
    return (size_t)((char *)__stack_top - (char *)__stack_limit);
}

size_t board_stack_used(void)
{
    const uint32_t *p = __stack_limit;
    while (p < __stack_top && *p == PAINT) ++p;
    return (size_t)((char *)__stack_top - (char *)p);
}
