# Builds libtwenty_crossing.a and the example program for a target; needs only a C99 compiler and libm.
#   make                          the host: libtwenty_crossing.a and ./twenty_crossing_example (--help for its options)
#   make lib                      the library alone (any TARGET)
#   make TARGET=aarch64-linux     64-bit Arm Linux (Jetson, Raspberry Pi)
#        with aarch64-linux-gnu-gcc (apt-get install gcc-aarch64-linux-gnu libc6-dev-arm64-cross):
#        twenty_crossing_example, run there or by qemu-aarch64 -L /usr/aarch64-linux-gnu ./twenty_crossing_example
#   make TARGET=cortex-m7         bare-metal Arm Cortex-M7, double-precision FPU (STM32F7/H7 class)
#        with arm-none-eabi-gcc (apt-get install gcc-arm-none-eabi libnewlib-arm-none-eabi):
#        twenty_crossing_example.elf for QEMU's mps2-an500, run by
#        qemu-system-arm -M mps2-an500 -nographic -semihosting -kernel twenty_crossing_example.elf
#   make TARGET=cortex-m4f        bare-metal Arm Cortex-M4F, single-precision FPU: doubles in software (STM32F4 class)
#        with arm-none-eabi-gcc (apt-get install gcc-arm-none-eabi libnewlib-arm-none-eabi):
#        twenty_crossing_example.elf for QEMU's mps2-an386, run by
#        qemu-system-arm -M mps2-an386 -nographic -semihosting -kernel twenty_crossing_example.elf
#     (a cross target's objects and library are in build/TARGET/)
#   make TARGET=... TIMER=external    on a board, the solvers' clock is the program's own
#                                 twenty_crossing_seconds() (see twenty_crossing_timer.h); default TIMER=systick there
#   make CFLAGS="..."             other flags (keep -std=c99: no floating-point contraction); the
#                                 target's machine flags are always added
#   make install PREFIX=/usr/local    the headers in PREFIX/include/twenty_crossing, the library in PREFIX/lib
# A robot program: cc -std=c99 -I<this directory> robot.c libtwenty_crossing.a -lm
TARGET ?= host
CC ?= cc
AR ?= ar
CFLAGS ?= -std=c99 -Wall -Wextra -pedantic -O2
PREFIX ?= /usr/local
SOURCES = twenty_crossing_R10_ekf.c twenty_crossing_R10_estimator.c twenty_crossing_R10_mhe.c twenty_crossing_R11_ekf.c twenty_crossing_R11_estimator.c twenty_crossing_R11_mhe.c twenty_crossing_R12_ekf.c twenty_crossing_R12_estimator.c twenty_crossing_R12_mhe.c twenty_crossing_R13_ekf.c twenty_crossing_R13_estimator.c twenty_crossing_R13_mhe.c twenty_crossing_R14_ekf.c twenty_crossing_R14_estimator.c twenty_crossing_R14_mhe.c twenty_crossing_R15_ekf.c twenty_crossing_R15_estimator.c twenty_crossing_R15_mhe.c twenty_crossing_R16_ekf.c twenty_crossing_R16_estimator.c twenty_crossing_R16_mhe.c twenty_crossing_R17_ekf.c twenty_crossing_R17_estimator.c twenty_crossing_R17_mhe.c twenty_crossing_R18_ekf.c twenty_crossing_R18_estimator.c twenty_crossing_R18_mhe.c twenty_crossing_R19_ekf.c twenty_crossing_R19_estimator.c twenty_crossing_R19_mhe.c twenty_crossing_R1_ekf.c twenty_crossing_R1_estimator.c twenty_crossing_R1_mhe.c twenty_crossing_R20_ekf.c twenty_crossing_R20_estimator.c twenty_crossing_R20_mhe.c twenty_crossing_R2_ekf.c twenty_crossing_R2_estimator.c twenty_crossing_R2_mhe.c twenty_crossing_R3_ekf.c twenty_crossing_R3_estimator.c twenty_crossing_R3_mhe.c twenty_crossing_R4_ekf.c twenty_crossing_R4_estimator.c twenty_crossing_R4_mhe.c twenty_crossing_R5_ekf.c twenty_crossing_R5_estimator.c twenty_crossing_R5_mhe.c twenty_crossing_R6_ekf.c twenty_crossing_R6_estimator.c twenty_crossing_R6_mhe.c twenty_crossing_R7_ekf.c twenty_crossing_R7_estimator.c twenty_crossing_R7_mhe.c twenty_crossing_R8_ekf.c twenty_crossing_R8_estimator.c twenty_crossing_R8_mhe.c twenty_crossing_R9_ekf.c twenty_crossing_R9_estimator.c twenty_crossing_R9_mhe.c twenty_crossing_nmpc.c twenty_crossing_qp.c twenty_crossing_station.c twenty_crossing_status.c twenty_crossing_timer.c
HEADERS = twenty_crossing_R10_ekf.h twenty_crossing_R10_ekf_functions.h twenty_crossing_R10_estimator.h twenty_crossing_R10_mhe.h twenty_crossing_R10_mhe_functions.h twenty_crossing_R11_ekf.h twenty_crossing_R11_ekf_functions.h twenty_crossing_R11_estimator.h twenty_crossing_R11_mhe.h twenty_crossing_R11_mhe_functions.h twenty_crossing_R12_ekf.h twenty_crossing_R12_ekf_functions.h twenty_crossing_R12_estimator.h twenty_crossing_R12_mhe.h twenty_crossing_R12_mhe_functions.h twenty_crossing_R13_ekf.h twenty_crossing_R13_ekf_functions.h twenty_crossing_R13_estimator.h twenty_crossing_R13_mhe.h twenty_crossing_R13_mhe_functions.h twenty_crossing_R14_ekf.h twenty_crossing_R14_ekf_functions.h twenty_crossing_R14_estimator.h twenty_crossing_R14_mhe.h twenty_crossing_R14_mhe_functions.h twenty_crossing_R15_ekf.h twenty_crossing_R15_ekf_functions.h twenty_crossing_R15_estimator.h twenty_crossing_R15_mhe.h twenty_crossing_R15_mhe_functions.h twenty_crossing_R16_ekf.h twenty_crossing_R16_ekf_functions.h twenty_crossing_R16_estimator.h twenty_crossing_R16_mhe.h twenty_crossing_R16_mhe_functions.h twenty_crossing_R17_ekf.h twenty_crossing_R17_ekf_functions.h twenty_crossing_R17_estimator.h twenty_crossing_R17_mhe.h twenty_crossing_R17_mhe_functions.h twenty_crossing_R18_ekf.h twenty_crossing_R18_ekf_functions.h twenty_crossing_R18_estimator.h twenty_crossing_R18_mhe.h twenty_crossing_R18_mhe_functions.h twenty_crossing_R19_ekf.h twenty_crossing_R19_ekf_functions.h twenty_crossing_R19_estimator.h twenty_crossing_R19_mhe.h twenty_crossing_R19_mhe_functions.h twenty_crossing_R1_ekf.h twenty_crossing_R1_ekf_functions.h twenty_crossing_R1_estimator.h twenty_crossing_R1_mhe.h twenty_crossing_R1_mhe_functions.h twenty_crossing_R20_ekf.h twenty_crossing_R20_ekf_functions.h twenty_crossing_R20_estimator.h twenty_crossing_R20_mhe.h twenty_crossing_R20_mhe_functions.h twenty_crossing_R2_ekf.h twenty_crossing_R2_ekf_functions.h twenty_crossing_R2_estimator.h twenty_crossing_R2_mhe.h twenty_crossing_R2_mhe_functions.h twenty_crossing_R3_ekf.h twenty_crossing_R3_ekf_functions.h twenty_crossing_R3_estimator.h twenty_crossing_R3_mhe.h twenty_crossing_R3_mhe_functions.h twenty_crossing_R4_ekf.h twenty_crossing_R4_ekf_functions.h twenty_crossing_R4_estimator.h twenty_crossing_R4_mhe.h twenty_crossing_R4_mhe_functions.h twenty_crossing_R5_ekf.h twenty_crossing_R5_ekf_functions.h twenty_crossing_R5_estimator.h twenty_crossing_R5_mhe.h twenty_crossing_R5_mhe_functions.h twenty_crossing_R6_ekf.h twenty_crossing_R6_ekf_functions.h twenty_crossing_R6_estimator.h twenty_crossing_R6_mhe.h twenty_crossing_R6_mhe_functions.h twenty_crossing_R7_ekf.h twenty_crossing_R7_ekf_functions.h twenty_crossing_R7_estimator.h twenty_crossing_R7_mhe.h twenty_crossing_R7_mhe_functions.h twenty_crossing_R8_ekf.h twenty_crossing_R8_ekf_functions.h twenty_crossing_R8_estimator.h twenty_crossing_R8_mhe.h twenty_crossing_R8_mhe_functions.h twenty_crossing_R9_ekf.h twenty_crossing_R9_ekf_functions.h twenty_crossing_R9_estimator.h twenty_crossing_R9_mhe.h twenty_crossing_R9_mhe_functions.h twenty_crossing_gate.h twenty_crossing_linalg.h twenty_crossing_modes.h twenty_crossing_nmpc.h twenty_crossing_nmpc_functions.h twenty_crossing_qp.h twenty_crossing_station.h twenty_crossing_status.h twenty_crossing_timer.h twenty_crossing_ekf_workspace.inc twenty_crossing_estimator_workspace.inc twenty_crossing_mhe_workspace.inc twenty_crossing_nmpc_workspace.inc twenty_crossing_qps_workspace.inc twenty_crossing_station_workspace.inc
BOARD_SOURCES = board/board_cortexm.c board/board_semihosting.c board/board_format.c

ifeq ($(TARGET),host)
CROSS =
OBJ =
MACHINE =
EXAMPLE = twenty_crossing_example
else ifeq ($(TARGET),aarch64-linux)
CROSS = aarch64-linux-gnu-
OBJ = build/aarch64-linux/
MACHINE =
EXAMPLE = twenty_crossing_example
else ifeq ($(TARGET),cortex-m7)
CROSS = arm-none-eabi-
OBJ = build/cortex-m7/
MACHINE = -mcpu=cortex-m7 -mfpu=fpv5-d16 -mfloat-abi=hard -mthumb -ffunction-sections -fdata-sections
LINKER_SCRIPT = board/cortex-m7.ld
EXAMPLE = twenty_crossing_example.elf
else ifeq ($(TARGET),cortex-m4f)
CROSS = arm-none-eabi-
OBJ = build/cortex-m4f/
MACHINE = -mcpu=cortex-m4 -mfpu=fpv4-sp-d16 -mfloat-abi=hard -mthumb -ffunction-sections -fdata-sections
LINKER_SCRIPT = board/cortex-m4f.ld
EXAMPLE = twenty_crossing_example.elf
else
$(error TARGET=$(TARGET): expected one of host, aarch64-linux, cortex-m7, cortex-m4f)
endif

ifdef CROSS
ifneq ($(origin CC),command line)
CC = $(CROSS)gcc
endif
ifneq ($(origin AR),command line)
AR = $(CROSS)ar
endif
endif
ifdef LINKER_SCRIPT
TIMER ?= systick
EXAMPLE_FLAGS = -DTWENTY_CROSSING_EXAMPLE_BARE_METAL
EXAMPLE_SOURCES = main.c $(BOARD_SOURCES)
EXAMPLE_LINK = -nostartfiles -Wl,--gc-sections -T $(LINKER_SCRIPT)
else
TIMER ?= hosted
EXAMPLE_SOURCES = main.c
endif
TIMER_FLAGS_hosted =
TIMER_FLAGS_systick = -DTWENTY_CROSSING_TIMER_SYSTICK
TIMER_FLAGS_external = -DTWENTY_CROSSING_TIMER_EXTERNAL
ifeq ($(filter $(TIMER),hosted systick external),)
$(error TIMER=$(TIMER): expected hosted, systick or external)
endif

LIBRARY = $(OBJ)libtwenty_crossing.a
OBJECTS = $(SOURCES:%.c=$(OBJ)%.o)
# the target the example was linked for last: another target relinks it
STAMP = build/example-target
ifneq ($(shell cat $(STAMP) 2>/dev/null),$(TARGET) $(TIMER))
.PHONY: $(EXAMPLE)
endif

all: $(LIBRARY) $(EXAMPLE)

lib: $(LIBRARY)

$(LIBRARY): $(OBJECTS)
	$(AR) rcs $@ $^

$(OBJ)%.o: %.c
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS) $(MACHINE) -c $< -o $@

# the clock is chosen when twenty_crossing_timer.c is compiled: another TIMER compiles it again
TIMER_STAMP = build/$(TARGET)/timer-$(TIMER)
$(OBJ)twenty_crossing_timer.o: twenty_crossing_timer.c $(TIMER_STAMP)
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS) $(MACHINE) $(TIMER_FLAGS_$(TIMER)) -c $< -o $@

$(TIMER_STAMP):
	@mkdir -p $(dir $@) && rm -f build/$(TARGET)/timer-* && touch $@

$(EXAMPLE): $(EXAMPLE_SOURCES) twenty_crossing_example.inc $(LIBRARY) $(LINKER_SCRIPT)
	$(CC) $(CFLAGS) $(MACHINE) $(EXAMPLE_FLAGS) $(EXAMPLE_SOURCES) $(LIBRARY) $(EXAMPLE_LINK) -lm -o $@
	@mkdir -p build && echo "$(TARGET) $(TIMER)" > $(STAMP)

install: $(LIBRARY)
	mkdir -p $(DESTDIR)$(PREFIX)/include/twenty_crossing $(DESTDIR)$(PREFIX)/lib
	cp $(HEADERS) $(DESTDIR)$(PREFIX)/include/twenty_crossing/
	cp $(LIBRARY) $(DESTDIR)$(PREFIX)/lib/

clean:
	rm -rf $(SOURCES:.c=.o) libtwenty_crossing.a twenty_crossing_example twenty_crossing_example.elf build

.PHONY: all lib install clean
