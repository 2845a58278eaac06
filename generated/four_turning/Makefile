# Builds libfour_turning.a and the example program for a target; needs only a C99 compiler and libm.
#   make                          the host: libfour_turning.a and ./four_turning_example (--help for its options)
#   make lib                      the library alone (any TARGET)
#   make TARGET=aarch64-linux     64-bit Arm Linux (Jetson, Raspberry Pi)
#        with aarch64-linux-gnu-gcc (apt-get install gcc-aarch64-linux-gnu libc6-dev-arm64-cross):
#        four_turning_example, run there or by qemu-aarch64 -L /usr/aarch64-linux-gnu ./four_turning_example
#   make TARGET=cortex-m7         bare-metal Arm Cortex-M7, double-precision FPU (STM32F7/H7 class)
#        with arm-none-eabi-gcc (apt-get install gcc-arm-none-eabi libnewlib-arm-none-eabi):
#        four_turning_example.elf for QEMU's mps2-an500, run by
#        qemu-system-arm -M mps2-an500 -nographic -semihosting -kernel four_turning_example.elf
#   make TARGET=cortex-m4f        bare-metal Arm Cortex-M4F, single-precision FPU: doubles in software (STM32F4 class)
#        with arm-none-eabi-gcc (apt-get install gcc-arm-none-eabi libnewlib-arm-none-eabi):
#        four_turning_example.elf for QEMU's mps2-an386, run by
#        qemu-system-arm -M mps2-an386 -nographic -semihosting -kernel four_turning_example.elf
#     (a cross target's objects and library are in build/TARGET/)
#   make TARGET=... TIMER=external    on a board, the solvers' clock is the program's own
#                                 four_turning_seconds() (see four_turning_timer.h); default TIMER=systick there
#   make CFLAGS="..."             other flags (keep -std=c99: no floating-point contraction); the
#                                 target's machine flags are always added
#   make install PREFIX=/usr/local    the headers in PREFIX/include/four_turning, the library in PREFIX/lib
# A robot program: cc -std=c99 -I<this directory> robot.c libfour_turning.a -lm
TARGET ?= host
CC ?= cc
AR ?= ar
CFLAGS ?= -std=c99 -Wall -Wextra -pedantic -O2
PREFIX ?= /usr/local
SOURCES = four_turning_A_ekf.c four_turning_A_estimator.c four_turning_A_mhe.c four_turning_B_ekf.c four_turning_B_estimator.c four_turning_B_mhe.c four_turning_C_ekf.c four_turning_C_estimator.c four_turning_C_mhe.c four_turning_D_ekf.c four_turning_D_estimator.c four_turning_D_mhe.c four_turning_nmpc.c four_turning_qp.c four_turning_station.c four_turning_status.c four_turning_timer.c
HEADERS = four_turning_A_ekf.h four_turning_A_ekf_functions.h four_turning_A_estimator.h four_turning_A_mhe.h four_turning_A_mhe_functions.h four_turning_B_ekf.h four_turning_B_ekf_functions.h four_turning_B_estimator.h four_turning_B_mhe.h four_turning_B_mhe_functions.h four_turning_C_ekf.h four_turning_C_ekf_functions.h four_turning_C_estimator.h four_turning_C_mhe.h four_turning_C_mhe_functions.h four_turning_D_ekf.h four_turning_D_ekf_functions.h four_turning_D_estimator.h four_turning_D_mhe.h four_turning_D_mhe_functions.h four_turning_gate.h four_turning_linalg.h four_turning_modes.h four_turning_nmpc.h four_turning_nmpc_functions.h four_turning_qp.h four_turning_station.h four_turning_status.h four_turning_timer.h four_turning_ekf_workspace.inc four_turning_estimator_workspace.inc four_turning_mhe_workspace.inc four_turning_nmpc_workspace.inc four_turning_qps_workspace.inc four_turning_station_workspace.inc
BOARD_SOURCES = board/board_cortexm.c board/board_semihosting.c board/board_format.c

ifeq ($(TARGET),host)
CROSS =
OBJ =
MACHINE =
EXAMPLE = four_turning_example
else ifeq ($(TARGET),aarch64-linux)
CROSS = aarch64-linux-gnu-
OBJ = build/aarch64-linux/
MACHINE =
EXAMPLE = four_turning_example
else ifeq ($(TARGET),cortex-m7)
CROSS = arm-none-eabi-
OBJ = build/cortex-m7/
MACHINE = -mcpu=cortex-m7 -mfpu=fpv5-d16 -mfloat-abi=hard -mthumb -ffunction-sections -fdata-sections
LINKER_SCRIPT = board/cortex-m7.ld
EXAMPLE = four_turning_example.elf
else ifeq ($(TARGET),cortex-m4f)
CROSS = arm-none-eabi-
OBJ = build/cortex-m4f/
MACHINE = -mcpu=cortex-m4 -mfpu=fpv4-sp-d16 -mfloat-abi=hard -mthumb -ffunction-sections -fdata-sections
LINKER_SCRIPT = board/cortex-m4f.ld
EXAMPLE = four_turning_example.elf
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
EXAMPLE_FLAGS = -DFOUR_TURNING_EXAMPLE_BARE_METAL
EXAMPLE_SOURCES = main.c $(BOARD_SOURCES)
EXAMPLE_LINK = -nostartfiles -Wl,--gc-sections -T $(LINKER_SCRIPT)
else
TIMER ?= hosted
EXAMPLE_SOURCES = main.c
endif
TIMER_FLAGS_hosted =
TIMER_FLAGS_systick = -DFOUR_TURNING_TIMER_SYSTICK
TIMER_FLAGS_external = -DFOUR_TURNING_TIMER_EXTERNAL
ifeq ($(filter $(TIMER),hosted systick external),)
$(error TIMER=$(TIMER): expected hosted, systick or external)
endif

LIBRARY = $(OBJ)libfour_turning.a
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

# the clock is chosen when four_turning_timer.c is compiled: another TIMER compiles it again
TIMER_STAMP = build/$(TARGET)/timer-$(TIMER)
$(OBJ)four_turning_timer.o: four_turning_timer.c $(TIMER_STAMP)
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS) $(MACHINE) $(TIMER_FLAGS_$(TIMER)) -c $< -o $@

$(TIMER_STAMP):
	@mkdir -p $(dir $@) && rm -f build/$(TARGET)/timer-* && touch $@

$(EXAMPLE): $(EXAMPLE_SOURCES) four_turning_example.inc $(LIBRARY) $(LINKER_SCRIPT)
	$(CC) $(CFLAGS) $(MACHINE) $(EXAMPLE_FLAGS) $(EXAMPLE_SOURCES) $(LIBRARY) $(EXAMPLE_LINK) -lm -o $@
	@mkdir -p build && echo "$(TARGET) $(TIMER)" > $(STAMP)

install: $(LIBRARY)
	mkdir -p $(DESTDIR)$(PREFIX)/include/four_turning $(DESTDIR)$(PREFIX)/lib
	cp $(HEADERS) $(DESTDIR)$(PREFIX)/include/four_turning/
	cp $(LIBRARY) $(DESTDIR)$(PREFIX)/lib/

clean:
	rm -rf $(SOURCES:.c=.o) libfour_turning.a four_turning_example four_turning_example.elf build

.PHONY: all lib install clean
