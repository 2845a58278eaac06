# Builds libmhe_vs_ekf.a and the example program for a target; needs only a C99 compiler and libm.
#   make                          the host: libmhe_vs_ekf.a and ./mhe_vs_ekf_example (--help for its options)
#   make lib                      the library alone (any TARGET)
#   make TARGET=aarch64-linux     64-bit Arm Linux (Jetson, Raspberry Pi)
#        with aarch64-linux-gnu-gcc (apt-get install gcc-aarch64-linux-gnu libc6-dev-arm64-cross):
#        mhe_vs_ekf_example, run there or by qemu-aarch64 -L /usr/aarch64-linux-gnu ./mhe_vs_ekf_example
#   make TARGET=cortex-m7         bare-metal Arm Cortex-M7, double-precision FPU (STM32F7/H7 class)
#        with arm-none-eabi-gcc (apt-get install gcc-arm-none-eabi libnewlib-arm-none-eabi):
#        mhe_vs_ekf_example.elf for QEMU's mps2-an500, run by
#        qemu-system-arm -M mps2-an500 -nographic -semihosting -kernel mhe_vs_ekf_example.elf
#   make TARGET=cortex-m4f        bare-metal Arm Cortex-M4F, single-precision FPU: doubles in software (STM32F4 class)
#        with arm-none-eabi-gcc (apt-get install gcc-arm-none-eabi libnewlib-arm-none-eabi):
#        mhe_vs_ekf_example.elf for QEMU's mps2-an386, run by
#        qemu-system-arm -M mps2-an386 -nographic -semihosting -kernel mhe_vs_ekf_example.elf
#     (a cross target's objects and library are in build/TARGET/)
#   make TARGET=... TIMER=external    on a board, the solvers' clock is the program's own
#                                 mhe_vs_ekf_seconds() (see mhe_vs_ekf_timer.h); default TIMER=systick there
#   make CFLAGS="..."             other flags (keep -std=c99: no floating-point contraction); the
#                                 target's machine flags are always added
#   make install PREFIX=/usr/local    the headers in PREFIX/include/mhe_vs_ekf, the library in PREFIX/lib
# A robot program: cc -std=c99 -I<this directory> robot.c libmhe_vs_ekf.a -lm
TARGET ?= host
CC ?= cc
AR ?= ar
CFLAGS ?= -std=c99 -Wall -Wextra -pedantic -O2
PREFIX ?= /usr/local
SOURCES = mhe_vs_ekf_R1_ekf.c mhe_vs_ekf_R1_estimator.c mhe_vs_ekf_R1_mhe.c mhe_vs_ekf_R2_ekf.c mhe_vs_ekf_R2_estimator.c mhe_vs_ekf_R2_mhe.c mhe_vs_ekf_R3_ekf.c mhe_vs_ekf_R3_estimator.c mhe_vs_ekf_R3_mhe.c mhe_vs_ekf_nmpc.c mhe_vs_ekf_qp.c mhe_vs_ekf_station.c mhe_vs_ekf_status.c mhe_vs_ekf_timer.c
HEADERS = mhe_vs_ekf_R1_ekf.h mhe_vs_ekf_R1_ekf_functions.h mhe_vs_ekf_R1_estimator.h mhe_vs_ekf_R1_mhe.h mhe_vs_ekf_R1_mhe_functions.h mhe_vs_ekf_R2_ekf.h mhe_vs_ekf_R2_ekf_functions.h mhe_vs_ekf_R2_estimator.h mhe_vs_ekf_R2_mhe.h mhe_vs_ekf_R2_mhe_functions.h mhe_vs_ekf_R3_ekf.h mhe_vs_ekf_R3_ekf_functions.h mhe_vs_ekf_R3_estimator.h mhe_vs_ekf_R3_mhe.h mhe_vs_ekf_R3_mhe_functions.h mhe_vs_ekf_gate.h mhe_vs_ekf_linalg.h mhe_vs_ekf_modes.h mhe_vs_ekf_nmpc.h mhe_vs_ekf_nmpc_functions.h mhe_vs_ekf_qp.h mhe_vs_ekf_station.h mhe_vs_ekf_status.h mhe_vs_ekf_timer.h mhe_vs_ekf_ekf_workspace.inc mhe_vs_ekf_estimator_workspace.inc mhe_vs_ekf_mhe_workspace.inc mhe_vs_ekf_nmpc_workspace.inc mhe_vs_ekf_qps_workspace.inc mhe_vs_ekf_station_workspace.inc
BOARD_SOURCES = board/board_cortexm.c board/board_semihosting.c board/board_format.c

ifeq ($(TARGET),host)
CROSS =
OBJ =
MACHINE =
EXAMPLE = mhe_vs_ekf_example
else ifeq ($(TARGET),aarch64-linux)
CROSS = aarch64-linux-gnu-
OBJ = build/aarch64-linux/
MACHINE =
EXAMPLE = mhe_vs_ekf_example
else ifeq ($(TARGET),cortex-m7)
CROSS = arm-none-eabi-
OBJ = build/cortex-m7/
MACHINE = -mcpu=cortex-m7 -mfpu=fpv5-d16 -mfloat-abi=hard -mthumb -ffunction-sections -fdata-sections
LINKER_SCRIPT = board/cortex-m7.ld
EXAMPLE = mhe_vs_ekf_example.elf
else ifeq ($(TARGET),cortex-m4f)
CROSS = arm-none-eabi-
OBJ = build/cortex-m4f/
MACHINE = -mcpu=cortex-m4 -mfpu=fpv4-sp-d16 -mfloat-abi=hard -mthumb -ffunction-sections -fdata-sections
LINKER_SCRIPT = board/cortex-m4f.ld
EXAMPLE = mhe_vs_ekf_example.elf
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
EXAMPLE_FLAGS = -DMHE_VS_EKF_EXAMPLE_BARE_METAL
EXAMPLE_SOURCES = main.c $(BOARD_SOURCES)
EXAMPLE_LINK = -nostartfiles -Wl,--gc-sections -T $(LINKER_SCRIPT)
else
TIMER ?= hosted
EXAMPLE_SOURCES = main.c
endif
TIMER_FLAGS_hosted =
TIMER_FLAGS_systick = -DMHE_VS_EKF_TIMER_SYSTICK
TIMER_FLAGS_external = -DMHE_VS_EKF_TIMER_EXTERNAL
ifeq ($(filter $(TIMER),hosted systick external),)
$(error TIMER=$(TIMER): expected hosted, systick or external)
endif

LIBRARY = $(OBJ)libmhe_vs_ekf.a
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

# the clock is chosen when mhe_vs_ekf_timer.c is compiled: another TIMER compiles it again
TIMER_STAMP = build/$(TARGET)/timer-$(TIMER)
$(OBJ)mhe_vs_ekf_timer.o: mhe_vs_ekf_timer.c $(TIMER_STAMP)
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS) $(MACHINE) $(TIMER_FLAGS_$(TIMER)) -c $< -o $@

$(TIMER_STAMP):
	@mkdir -p $(dir $@) && rm -f build/$(TARGET)/timer-* && touch $@

$(EXAMPLE): $(EXAMPLE_SOURCES) mhe_vs_ekf_example.inc $(LIBRARY) $(LINKER_SCRIPT)
	$(CC) $(CFLAGS) $(MACHINE) $(EXAMPLE_FLAGS) $(EXAMPLE_SOURCES) $(LIBRARY) $(EXAMPLE_LINK) -lm -o $@
	@mkdir -p build && echo "$(TARGET) $(TIMER)" > $(STAMP)

install: $(LIBRARY)
	mkdir -p $(DESTDIR)$(PREFIX)/include/mhe_vs_ekf $(DESTDIR)$(PREFIX)/lib
	cp $(HEADERS) $(DESTDIR)$(PREFIX)/include/mhe_vs_ekf/
	cp $(LIBRARY) $(DESTDIR)$(PREFIX)/lib/

clean:
	rm -rf $(SOURCES:.c=.o) libmhe_vs_ekf.a mhe_vs_ekf_example mhe_vs_ekf_example.elf build

.PHONY: all lib install clean
