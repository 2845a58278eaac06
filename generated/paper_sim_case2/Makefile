# Builds libpaper_sim_case2.a and the example program for a target; needs only a C99 compiler and libm.
#   make                          the host: libpaper_sim_case2.a and ./paper_sim_case2_example (--help for its options)
#   make lib                      the library alone (any TARGET)
#   make TARGET=aarch64-linux     64-bit Arm Linux (Jetson, Raspberry Pi)
#        with aarch64-linux-gnu-gcc (apt-get install gcc-aarch64-linux-gnu libc6-dev-arm64-cross):
#        paper_sim_case2_example, run there or by qemu-aarch64 -L /usr/aarch64-linux-gnu ./paper_sim_case2_example
#   make TARGET=cortex-m7         bare-metal Arm Cortex-M7, double-precision FPU (STM32F7/H7 class)
#        with arm-none-eabi-gcc (apt-get install gcc-arm-none-eabi libnewlib-arm-none-eabi):
#        paper_sim_case2_example.elf for QEMU's mps2-an500, run by
#        qemu-system-arm -M mps2-an500 -nographic -semihosting -kernel paper_sim_case2_example.elf
#   make TARGET=cortex-m4f        bare-metal Arm Cortex-M4F, single-precision FPU: doubles in software (STM32F4 class)
#        with arm-none-eabi-gcc (apt-get install gcc-arm-none-eabi libnewlib-arm-none-eabi):
#        paper_sim_case2_example.elf for QEMU's mps2-an386, run by
#        qemu-system-arm -M mps2-an386 -nographic -semihosting -kernel paper_sim_case2_example.elf
#     (a cross target's objects and library are in build/TARGET/)
#   make TARGET=... TIMER=external    on a board, the solvers' clock is the program's own
#                                 paper_sim_case2_seconds() (see paper_sim_case2_timer.h); default TIMER=systick there
#   make CFLAGS="..."             other flags (keep -std=c99: no floating-point contraction); the
#                                 target's machine flags are always added
#   make install PREFIX=/usr/local    the headers in PREFIX/include/paper_sim_case2, the library in PREFIX/lib
# A robot program: cc -std=c99 -I<this directory> robot.c libpaper_sim_case2.a -lm
TARGET ?= host
CC ?= cc
AR ?= ar
CFLAGS ?= -std=c99 -Wall -Wextra -pedantic -O2
PREFIX ?= /usr/local
SOURCES = paper_sim_case2_R1_ekf.c paper_sim_case2_R1_estimator.c paper_sim_case2_R1_mhe.c paper_sim_case2_R2_ekf.c paper_sim_case2_R2_estimator.c paper_sim_case2_R2_mhe.c paper_sim_case2_R3_ekf.c paper_sim_case2_R3_estimator.c paper_sim_case2_R3_mhe.c paper_sim_case2_nmpc.c paper_sim_case2_qp.c paper_sim_case2_station.c paper_sim_case2_status.c paper_sim_case2_timer.c
HEADERS = paper_sim_case2_R1_ekf.h paper_sim_case2_R1_ekf_functions.h paper_sim_case2_R1_estimator.h paper_sim_case2_R1_mhe.h paper_sim_case2_R1_mhe_functions.h paper_sim_case2_R2_ekf.h paper_sim_case2_R2_ekf_functions.h paper_sim_case2_R2_estimator.h paper_sim_case2_R2_mhe.h paper_sim_case2_R2_mhe_functions.h paper_sim_case2_R3_ekf.h paper_sim_case2_R3_ekf_functions.h paper_sim_case2_R3_estimator.h paper_sim_case2_R3_mhe.h paper_sim_case2_R3_mhe_functions.h paper_sim_case2_gate.h paper_sim_case2_linalg.h paper_sim_case2_modes.h paper_sim_case2_nmpc.h paper_sim_case2_nmpc_functions.h paper_sim_case2_qp.h paper_sim_case2_station.h paper_sim_case2_status.h paper_sim_case2_timer.h paper_sim_case2_ekf_workspace.inc paper_sim_case2_estimator_workspace.inc paper_sim_case2_mhe_workspace.inc paper_sim_case2_nmpc_workspace.inc paper_sim_case2_qps_workspace.inc paper_sim_case2_station_workspace.inc
BOARD_SOURCES = board/board_cortexm.c board/board_semihosting.c board/board_format.c

ifeq ($(TARGET),host)
CROSS =
OBJ =
MACHINE =
EXAMPLE = paper_sim_case2_example
else ifeq ($(TARGET),aarch64-linux)
CROSS = aarch64-linux-gnu-
OBJ = build/aarch64-linux/
MACHINE =
EXAMPLE = paper_sim_case2_example
else ifeq ($(TARGET),cortex-m7)
CROSS = arm-none-eabi-
OBJ = build/cortex-m7/
MACHINE = -mcpu=cortex-m7 -mfpu=fpv5-d16 -mfloat-abi=hard -mthumb -ffunction-sections -fdata-sections
LINKER_SCRIPT = board/cortex-m7.ld
EXAMPLE = paper_sim_case2_example.elf
else ifeq ($(TARGET),cortex-m4f)
CROSS = arm-none-eabi-
OBJ = build/cortex-m4f/
MACHINE = -mcpu=cortex-m4 -mfpu=fpv4-sp-d16 -mfloat-abi=hard -mthumb -ffunction-sections -fdata-sections
LINKER_SCRIPT = board/cortex-m4f.ld
EXAMPLE = paper_sim_case2_example.elf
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
EXAMPLE_FLAGS = -DPAPER_SIM_CASE2_EXAMPLE_BARE_METAL
EXAMPLE_SOURCES = main.c $(BOARD_SOURCES)
EXAMPLE_LINK = -nostartfiles -Wl,--gc-sections -T $(LINKER_SCRIPT)
else
TIMER ?= hosted
EXAMPLE_SOURCES = main.c
endif
TIMER_FLAGS_hosted =
TIMER_FLAGS_systick = -DPAPER_SIM_CASE2_TIMER_SYSTICK
TIMER_FLAGS_external = -DPAPER_SIM_CASE2_TIMER_EXTERNAL
ifeq ($(filter $(TIMER),hosted systick external),)
$(error TIMER=$(TIMER): expected hosted, systick or external)
endif

LIBRARY = $(OBJ)libpaper_sim_case2.a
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

# the clock is chosen when paper_sim_case2_timer.c is compiled: another TIMER compiles it again
TIMER_STAMP = build/$(TARGET)/timer-$(TIMER)
$(OBJ)paper_sim_case2_timer.o: paper_sim_case2_timer.c $(TIMER_STAMP)
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS) $(MACHINE) $(TIMER_FLAGS_$(TIMER)) -c $< -o $@

$(TIMER_STAMP):
	@mkdir -p $(dir $@) && rm -f build/$(TARGET)/timer-* && touch $@

$(EXAMPLE): $(EXAMPLE_SOURCES) paper_sim_case2_example.inc $(LIBRARY) $(LINKER_SCRIPT)
	$(CC) $(CFLAGS) $(MACHINE) $(EXAMPLE_FLAGS) $(EXAMPLE_SOURCES) $(LIBRARY) $(EXAMPLE_LINK) -lm -o $@
	@mkdir -p build && echo "$(TARGET) $(TIMER)" > $(STAMP)

install: $(LIBRARY)
	mkdir -p $(DESTDIR)$(PREFIX)/include/paper_sim_case2 $(DESTDIR)$(PREFIX)/lib
	cp $(HEADERS) $(DESTDIR)$(PREFIX)/include/paper_sim_case2/
	cp $(LIBRARY) $(DESTDIR)$(PREFIX)/lib/

clean:
	rm -rf $(SOURCES:.c=.o) libpaper_sim_case2.a paper_sim_case2_example paper_sim_case2_example.elf build

.PHONY: all lib install clean
