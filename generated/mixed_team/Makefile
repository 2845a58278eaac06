# Builds libmixed_team.a and the example program for a target; needs only a C99 compiler and libm.
#   make                          the host: libmixed_team.a and ./mixed_team_example (--help for its options)
#   make lib                      the library alone (any TARGET)
#   make TARGET=aarch64-linux     64-bit Arm Linux (Jetson, Raspberry Pi)
#        with aarch64-linux-gnu-gcc (apt-get install gcc-aarch64-linux-gnu libc6-dev-arm64-cross):
#        mixed_team_example, run there or by qemu-aarch64 -L /usr/aarch64-linux-gnu ./mixed_team_example
#   make TARGET=cortex-m7         bare-metal Arm Cortex-M7, double-precision FPU (STM32F7/H7 class)
#        with arm-none-eabi-gcc (apt-get install gcc-arm-none-eabi libnewlib-arm-none-eabi):
#        mixed_team_example.elf for QEMU's mps2-an500, run by
#        qemu-system-arm -M mps2-an500 -nographic -semihosting -kernel mixed_team_example.elf
#   make TARGET=cortex-m4f        bare-metal Arm Cortex-M4F, single-precision FPU: doubles in software (STM32F4 class)
#        with arm-none-eabi-gcc (apt-get install gcc-arm-none-eabi libnewlib-arm-none-eabi):
#        mixed_team_example.elf for QEMU's mps2-an386, run by
#        qemu-system-arm -M mps2-an386 -nographic -semihosting -kernel mixed_team_example.elf
#     (a cross target's objects and library are in build/TARGET/)
#   make TARGET=... TIMER=external    on a board, the solvers' clock is the program's own
#                                 mixed_team_seconds() (see mixed_team_timer.h); default TIMER=systick there
#   make CFLAGS="..."             other flags (keep -std=c99: no floating-point contraction); the
#                                 target's machine flags are always added
#   make install PREFIX=/usr/local    the headers in PREFIX/include/mixed_team, the library in PREFIX/lib
# A robot program: cc -std=c99 -I<this directory> robot.c libmixed_team.a -lm
TARGET ?= host
CC ?= cc
AR ?= ar
CFLAGS ?= -std=c99 -Wall -Wextra -pedantic -O2
PREFIX ?= /usr/local
SOURCES = mixed_team_A1_ekf.c mixed_team_A1_estimator.c mixed_team_A1_mhe.c mixed_team_A2_ekf.c mixed_team_A2_estimator.c mixed_team_A2_mhe.c mixed_team_G1_ekf.c mixed_team_G1_estimator.c mixed_team_G1_mhe.c mixed_team_G2_ekf.c mixed_team_G2_estimator.c mixed_team_G2_mhe.c mixed_team_nmpc.c mixed_team_qp.c mixed_team_station.c mixed_team_status.c mixed_team_timer.c
HEADERS = mixed_team_A1_ekf.h mixed_team_A1_ekf_functions.h mixed_team_A1_estimator.h mixed_team_A1_mhe.h mixed_team_A1_mhe_functions.h mixed_team_A2_ekf.h mixed_team_A2_ekf_functions.h mixed_team_A2_estimator.h mixed_team_A2_mhe.h mixed_team_A2_mhe_functions.h mixed_team_G1_ekf.h mixed_team_G1_ekf_functions.h mixed_team_G1_estimator.h mixed_team_G1_mhe.h mixed_team_G1_mhe_functions.h mixed_team_G2_ekf.h mixed_team_G2_ekf_functions.h mixed_team_G2_estimator.h mixed_team_G2_mhe.h mixed_team_G2_mhe_functions.h mixed_team_gate.h mixed_team_linalg.h mixed_team_modes.h mixed_team_nmpc.h mixed_team_nmpc_functions.h mixed_team_qp.h mixed_team_station.h mixed_team_status.h mixed_team_timer.h mixed_team_ekf_workspace.inc mixed_team_estimator_workspace.inc mixed_team_mhe_workspace.inc mixed_team_nmpc_workspace.inc mixed_team_qps_workspace.inc mixed_team_station_workspace.inc
BOARD_SOURCES = board/board_cortexm.c board/board_semihosting.c board/board_format.c

ifeq ($(TARGET),host)
CROSS =
OBJ =
MACHINE =
EXAMPLE = mixed_team_example
else ifeq ($(TARGET),aarch64-linux)
CROSS = aarch64-linux-gnu-
OBJ = build/aarch64-linux/
MACHINE =
EXAMPLE = mixed_team_example
else ifeq ($(TARGET),cortex-m7)
CROSS = arm-none-eabi-
OBJ = build/cortex-m7/
MACHINE = -mcpu=cortex-m7 -mfpu=fpv5-d16 -mfloat-abi=hard -mthumb -ffunction-sections -fdata-sections
LINKER_SCRIPT = board/cortex-m7.ld
EXAMPLE = mixed_team_example.elf
else ifeq ($(TARGET),cortex-m4f)
CROSS = arm-none-eabi-
OBJ = build/cortex-m4f/
MACHINE = -mcpu=cortex-m4 -mfpu=fpv4-sp-d16 -mfloat-abi=hard -mthumb -ffunction-sections -fdata-sections
LINKER_SCRIPT = board/cortex-m4f.ld
EXAMPLE = mixed_team_example.elf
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
EXAMPLE_FLAGS = -DMIXED_TEAM_EXAMPLE_BARE_METAL
EXAMPLE_SOURCES = main.c $(BOARD_SOURCES)
EXAMPLE_LINK = -nostartfiles -Wl,--gc-sections -T $(LINKER_SCRIPT)
else
TIMER ?= hosted
EXAMPLE_SOURCES = main.c
endif
TIMER_FLAGS_hosted =
TIMER_FLAGS_systick = -DMIXED_TEAM_TIMER_SYSTICK
TIMER_FLAGS_external = -DMIXED_TEAM_TIMER_EXTERNAL
ifeq ($(filter $(TIMER),hosted systick external),)
$(error TIMER=$(TIMER): expected hosted, systick or external)
endif

LIBRARY = $(OBJ)libmixed_team.a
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

# the clock is chosen when mixed_team_timer.c is compiled: another TIMER compiles it again
TIMER_STAMP = build/$(TARGET)/timer-$(TIMER)
$(OBJ)mixed_team_timer.o: mixed_team_timer.c $(TIMER_STAMP)
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS) $(MACHINE) $(TIMER_FLAGS_$(TIMER)) -c $< -o $@

$(TIMER_STAMP):
	@mkdir -p $(dir $@) && rm -f build/$(TARGET)/timer-* && touch $@

$(EXAMPLE): $(EXAMPLE_SOURCES) mixed_team_example.inc $(LIBRARY) $(LINKER_SCRIPT)
	$(CC) $(CFLAGS) $(MACHINE) $(EXAMPLE_FLAGS) $(EXAMPLE_SOURCES) $(LIBRARY) $(EXAMPLE_LINK) -lm -o $@
	@mkdir -p build && echo "$(TARGET) $(TIMER)" > $(STAMP)

install: $(LIBRARY)
	mkdir -p $(DESTDIR)$(PREFIX)/include/mixed_team $(DESTDIR)$(PREFIX)/lib
	cp $(HEADERS) $(DESTDIR)$(PREFIX)/include/mixed_team/
	cp $(LIBRARY) $(DESTDIR)$(PREFIX)/lib/

clean:
	rm -rf $(SOURCES:.c=.o) libmixed_team.a mixed_team_example mixed_team_example.elf build

.PHONY: all lib install clean
