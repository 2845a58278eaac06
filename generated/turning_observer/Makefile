# Builds libturning_observer.a and the example program for a target; needs only a C99 compiler and libm.
#   make                          the host: libturning_observer.a and ./turning_observer_example (--help for its options)
#   make lib                      the library alone (any TARGET)
#   make TARGET=aarch64-linux     64-bit Arm Linux (Jetson, Raspberry Pi)
#        with aarch64-linux-gnu-gcc (apt-get install gcc-aarch64-linux-gnu libc6-dev-arm64-cross):
#        turning_observer_example, run there or by qemu-aarch64 -L /usr/aarch64-linux-gnu ./turning_observer_example
#   make TARGET=cortex-m7         bare-metal Arm Cortex-M7, double-precision FPU (STM32F7/H7 class)
#        with arm-none-eabi-gcc (apt-get install gcc-arm-none-eabi libnewlib-arm-none-eabi):
#        turning_observer_example.elf for QEMU's mps2-an500, run by
#        qemu-system-arm -M mps2-an500 -nographic -semihosting -kernel turning_observer_example.elf
#   make TARGET=cortex-m4f        bare-metal Arm Cortex-M4F, single-precision FPU: doubles in software (STM32F4 class)
#        with arm-none-eabi-gcc (apt-get install gcc-arm-none-eabi libnewlib-arm-none-eabi):
#        turning_observer_example.elf for QEMU's mps2-an386, run by
#        qemu-system-arm -M mps2-an386 -nographic -semihosting -kernel turning_observer_example.elf
#     (a cross target's objects and library are in build/TARGET/)
#   make TARGET=... TIMER=external    on a board, the solvers' clock is the program's own
#                                 turning_observer_seconds() (see turning_observer_timer.h); default TIMER=systick there
#   make CFLAGS="..."             other flags (keep -std=c99: no floating-point contraction); the
#                                 target's machine flags are always added
#   make install PREFIX=/usr/local    the headers in PREFIX/include/turning_observer, the library in PREFIX/lib
# A robot program: cc -std=c99 -I<this directory> robot.c libturning_observer.a -lm
TARGET ?= host
CC ?= cc
AR ?= ar
CFLAGS ?= -std=c99 -Wall -Wextra -pedantic -O2
PREFIX ?= /usr/local
SOURCES = turning_observer_A1_ekf.c turning_observer_A1_estimator.c turning_observer_A1_mhe.c turning_observer_A2_ekf.c turning_observer_A2_estimator.c turning_observer_A2_mhe.c turning_observer_G3_ekf.c turning_observer_G3_estimator.c turning_observer_G3_mhe.c turning_observer_H_ekf.c turning_observer_H_estimator.c turning_observer_H_mhe.c turning_observer_N_ekf.c turning_observer_N_estimator.c turning_observer_N_mhe.c turning_observer_nmpc.c turning_observer_qp.c turning_observer_station.c turning_observer_status.c turning_observer_timer.c
HEADERS = turning_observer_A1_ekf.h turning_observer_A1_ekf_functions.h turning_observer_A1_estimator.h turning_observer_A1_mhe.h turning_observer_A1_mhe_functions.h turning_observer_A2_ekf.h turning_observer_A2_ekf_functions.h turning_observer_A2_estimator.h turning_observer_A2_mhe.h turning_observer_A2_mhe_functions.h turning_observer_G3_ekf.h turning_observer_G3_ekf_functions.h turning_observer_G3_estimator.h turning_observer_G3_mhe.h turning_observer_G3_mhe_functions.h turning_observer_H_ekf.h turning_observer_H_ekf_functions.h turning_observer_H_estimator.h turning_observer_H_mhe.h turning_observer_H_mhe_functions.h turning_observer_N_ekf.h turning_observer_N_ekf_functions.h turning_observer_N_estimator.h turning_observer_N_mhe.h turning_observer_N_mhe_functions.h turning_observer_gate.h turning_observer_linalg.h turning_observer_modes.h turning_observer_nmpc.h turning_observer_nmpc_functions.h turning_observer_qp.h turning_observer_station.h turning_observer_status.h turning_observer_timer.h turning_observer_ekf_workspace.inc turning_observer_estimator_workspace.inc turning_observer_mhe_workspace.inc turning_observer_nmpc_workspace.inc turning_observer_qps_workspace.inc turning_observer_station_workspace.inc
BOARD_SOURCES = board/board_cortexm.c board/board_semihosting.c board/board_format.c

ifeq ($(TARGET),host)
CROSS =
OBJ =
MACHINE =
EXAMPLE = turning_observer_example
else ifeq ($(TARGET),aarch64-linux)
CROSS = aarch64-linux-gnu-
OBJ = build/aarch64-linux/
MACHINE =
EXAMPLE = turning_observer_example
else ifeq ($(TARGET),cortex-m7)
CROSS = arm-none-eabi-
OBJ = build/cortex-m7/
MACHINE = -mcpu=cortex-m7 -mfpu=fpv5-d16 -mfloat-abi=hard -mthumb -ffunction-sections -fdata-sections
LINKER_SCRIPT = board/cortex-m7.ld
EXAMPLE = turning_observer_example.elf
else ifeq ($(TARGET),cortex-m4f)
CROSS = arm-none-eabi-
OBJ = build/cortex-m4f/
MACHINE = -mcpu=cortex-m4 -mfpu=fpv4-sp-d16 -mfloat-abi=hard -mthumb -ffunction-sections -fdata-sections
LINKER_SCRIPT = board/cortex-m4f.ld
EXAMPLE = turning_observer_example.elf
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
EXAMPLE_FLAGS = -DTURNING_OBSERVER_EXAMPLE_BARE_METAL
EXAMPLE_SOURCES = main.c $(BOARD_SOURCES)
EXAMPLE_LINK = -nostartfiles -Wl,--gc-sections -T $(LINKER_SCRIPT)
else
TIMER ?= hosted
EXAMPLE_SOURCES = main.c
endif
TIMER_FLAGS_hosted =
TIMER_FLAGS_systick = -DTURNING_OBSERVER_TIMER_SYSTICK
TIMER_FLAGS_external = -DTURNING_OBSERVER_TIMER_EXTERNAL
ifeq ($(filter $(TIMER),hosted systick external),)
$(error TIMER=$(TIMER): expected hosted, systick or external)
endif

LIBRARY = $(OBJ)libturning_observer.a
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

# the clock is chosen when turning_observer_timer.c is compiled: another TIMER compiles it again
TIMER_STAMP = build/$(TARGET)/timer-$(TIMER)
$(OBJ)turning_observer_timer.o: turning_observer_timer.c $(TIMER_STAMP)
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS) $(MACHINE) $(TIMER_FLAGS_$(TIMER)) -c $< -o $@

$(TIMER_STAMP):
	@mkdir -p $(dir $@) && rm -f build/$(TARGET)/timer-* && touch $@

$(EXAMPLE): $(EXAMPLE_SOURCES) turning_observer_example.inc $(LIBRARY) $(LINKER_SCRIPT)
	$(CC) $(CFLAGS) $(MACHINE) $(EXAMPLE_FLAGS) $(EXAMPLE_SOURCES) $(LIBRARY) $(EXAMPLE_LINK) -lm -o $@
	@mkdir -p build && echo "$(TARGET) $(TIMER)" > $(STAMP)

install: $(LIBRARY)
	mkdir -p $(DESTDIR)$(PREFIX)/include/turning_observer $(DESTDIR)$(PREFIX)/lib
	cp $(HEADERS) $(DESTDIR)$(PREFIX)/include/turning_observer/
	cp $(LIBRARY) $(DESTDIR)$(PREFIX)/lib/

clean:
	rm -rf $(SOURCES:.c=.o) libturning_observer.a turning_observer_example turning_observer_example.elf build

.PHONY: all lib install clean
