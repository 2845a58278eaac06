# Builds libpaper_experiment.a and the example program for a target; needs only a C99 compiler and libm.
#   make                          the host: libpaper_experiment.a and ./paper_experiment_example (--help for its options)
#   make lib                      the library alone (any TARGET)
#   make TARGET=aarch64-linux     64-bit Arm Linux (Jetson, Raspberry Pi)
#        with aarch64-linux-gnu-gcc (apt-get install gcc-aarch64-linux-gnu libc6-dev-arm64-cross):
#        paper_experiment_example, run there or by qemu-aarch64 -L /usr/aarch64-linux-gnu ./paper_experiment_example
#   make TARGET=cortex-m7         bare-metal Arm Cortex-M7, double-precision FPU (STM32F7/H7 class)
#        with arm-none-eabi-gcc (apt-get install gcc-arm-none-eabi libnewlib-arm-none-eabi):
#        paper_experiment_example.elf for QEMU's mps2-an500, run by
#        qemu-system-arm -M mps2-an500 -nographic -semihosting -kernel paper_experiment_example.elf
#   make TARGET=cortex-m4f        bare-metal Arm Cortex-M4F, single-precision FPU: doubles in software (STM32F4 class)
#        with arm-none-eabi-gcc (apt-get install gcc-arm-none-eabi libnewlib-arm-none-eabi):
#        paper_experiment_example.elf for QEMU's mps2-an386, run by
#        qemu-system-arm -M mps2-an386 -nographic -semihosting -kernel paper_experiment_example.elf
#     (a cross target's objects and library are in build/TARGET/)
#   make TARGET=... TIMER=external    on a board, the solvers' clock is the program's own
#                                 paper_experiment_seconds() (see paper_experiment_timer.h); default TIMER=systick there
#   make CFLAGS="..."             other flags (keep -std=c99: no floating-point contraction); the
#                                 target's machine flags are always added
#   make install PREFIX=/usr/local    the headers in PREFIX/include/paper_experiment, the library in PREFIX/lib
# A robot program: cc -std=c99 -I<this directory> robot.c libpaper_experiment.a -lm
TARGET ?= host
CC ?= cc
AR ?= ar
CFLAGS ?= -std=c99 -Wall -Wextra -pedantic -O2
PREFIX ?= /usr/local
SOURCES = paper_experiment_R1_ekf.c paper_experiment_R1_estimator.c paper_experiment_R1_mhe.c paper_experiment_R2_ekf.c paper_experiment_R2_estimator.c paper_experiment_R2_mhe.c paper_experiment_nmpc.c paper_experiment_qp.c paper_experiment_station.c paper_experiment_status.c paper_experiment_timer.c
HEADERS = paper_experiment_R1_ekf.h paper_experiment_R1_ekf_functions.h paper_experiment_R1_estimator.h paper_experiment_R1_mhe.h paper_experiment_R1_mhe_functions.h paper_experiment_R2_ekf.h paper_experiment_R2_ekf_functions.h paper_experiment_R2_estimator.h paper_experiment_R2_mhe.h paper_experiment_R2_mhe_functions.h paper_experiment_gate.h paper_experiment_linalg.h paper_experiment_modes.h paper_experiment_nmpc.h paper_experiment_nmpc_functions.h paper_experiment_qp.h paper_experiment_station.h paper_experiment_status.h paper_experiment_timer.h paper_experiment_ekf_workspace.inc paper_experiment_estimator_workspace.inc paper_experiment_mhe_workspace.inc paper_experiment_nmpc_workspace.inc paper_experiment_qps_workspace.inc paper_experiment_station_workspace.inc
BOARD_SOURCES = board/board_cortexm.c board/board_semihosting.c board/board_format.c

ifeq ($(TARGET),host)
CROSS =
OBJ =
MACHINE =
EXAMPLE = paper_experiment_example
else ifeq ($(TARGET),aarch64-linux)
CROSS = aarch64-linux-gnu-
OBJ = build/aarch64-linux/
MACHINE =
EXAMPLE = paper_experiment_example
else ifeq ($(TARGET),cortex-m7)
CROSS = arm-none-eabi-
OBJ = build/cortex-m7/
MACHINE = -mcpu=cortex-m7 -mfpu=fpv5-d16 -mfloat-abi=hard -mthumb -ffunction-sections -fdata-sections
LINKER_SCRIPT = board/cortex-m7.ld
EXAMPLE = paper_experiment_example.elf
else ifeq ($(TARGET),cortex-m4f)
CROSS = arm-none-eabi-
OBJ = build/cortex-m4f/
MACHINE = -mcpu=cortex-m4 -mfpu=fpv4-sp-d16 -mfloat-abi=hard -mthumb -ffunction-sections -fdata-sections
LINKER_SCRIPT = board/cortex-m4f.ld
EXAMPLE = paper_experiment_example.elf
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
EXAMPLE_FLAGS = -DPAPER_EXPERIMENT_EXAMPLE_BARE_METAL
EXAMPLE_SOURCES = main.c $(BOARD_SOURCES)
EXAMPLE_LINK = -nostartfiles -Wl,--gc-sections -T $(LINKER_SCRIPT)
else
TIMER ?= hosted
EXAMPLE_SOURCES = main.c
endif
TIMER_FLAGS_hosted =
TIMER_FLAGS_systick = -DPAPER_EXPERIMENT_TIMER_SYSTICK
TIMER_FLAGS_external = -DPAPER_EXPERIMENT_TIMER_EXTERNAL
ifeq ($(filter $(TIMER),hosted systick external),)
$(error TIMER=$(TIMER): expected hosted, systick or external)
endif

LIBRARY = $(OBJ)libpaper_experiment.a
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

# the clock is chosen when paper_experiment_timer.c is compiled: another TIMER compiles it again
TIMER_STAMP = build/$(TARGET)/timer-$(TIMER)
$(OBJ)paper_experiment_timer.o: paper_experiment_timer.c $(TIMER_STAMP)
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS) $(MACHINE) $(TIMER_FLAGS_$(TIMER)) -c $< -o $@

$(TIMER_STAMP):
	@mkdir -p $(dir $@) && rm -f build/$(TARGET)/timer-* && touch $@

$(EXAMPLE): $(EXAMPLE_SOURCES) paper_experiment_example.inc $(LIBRARY) $(LINKER_SCRIPT)
	$(CC) $(CFLAGS) $(MACHINE) $(EXAMPLE_FLAGS) $(EXAMPLE_SOURCES) $(LIBRARY) $(EXAMPLE_LINK) -lm -o $@
	@mkdir -p build && echo "$(TARGET) $(TIMER)" > $(STAMP)

install: $(LIBRARY)
	mkdir -p $(DESTDIR)$(PREFIX)/include/paper_experiment $(DESTDIR)$(PREFIX)/lib
	cp $(HEADERS) $(DESTDIR)$(PREFIX)/include/paper_experiment/
	cp $(LIBRARY) $(DESTDIR)$(PREFIX)/lib/

clean:
	rm -rf $(SOURCES:.c=.o) libpaper_experiment.a paper_experiment_example paper_experiment_example.elf build

.PHONY: all lib install clean
