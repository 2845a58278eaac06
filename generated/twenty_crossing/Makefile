# Builds libtwenty_crossing.a and the example program twenty_crossing_example; needs only a C99 compiler and libm.
#   make                          the library and the example (./twenty_crossing_example --help for its options)
#   make CFLAGS="..."             other flags (keep -std=c99: no floating-point contraction)
#   make install PREFIX=/usr/local    the headers in PREFIX/include/twenty_crossing, the library in PREFIX/lib
# A robot program: cc -std=c99 -I<this directory> robot.c libtwenty_crossing.a -lm
CC ?= cc
AR ?= ar
CFLAGS ?= -std=c99 -Wall -Wextra -pedantic -O2
PREFIX ?= /usr/local
SOURCES = twenty_crossing_R10_ekf.c twenty_crossing_R10_estimator.c twenty_crossing_R10_mhe.c twenty_crossing_R11_ekf.c twenty_crossing_R11_estimator.c twenty_crossing_R11_mhe.c twenty_crossing_R12_ekf.c twenty_crossing_R12_estimator.c twenty_crossing_R12_mhe.c twenty_crossing_R13_ekf.c twenty_crossing_R13_estimator.c twenty_crossing_R13_mhe.c twenty_crossing_R14_ekf.c twenty_crossing_R14_estimator.c twenty_crossing_R14_mhe.c twenty_crossing_R15_ekf.c twenty_crossing_R15_estimator.c twenty_crossing_R15_mhe.c twenty_crossing_R16_ekf.c twenty_crossing_R16_estimator.c twenty_crossing_R16_mhe.c twenty_crossing_R17_ekf.c twenty_crossing_R17_estimator.c twenty_crossing_R17_mhe.c twenty_crossing_R18_ekf.c twenty_crossing_R18_estimator.c twenty_crossing_R18_mhe.c twenty_crossing_R19_ekf.c twenty_crossing_R19_estimator.c twenty_crossing_R19_mhe.c twenty_crossing_R1_ekf.c twenty_crossing_R1_estimator.c twenty_crossing_R1_mhe.c twenty_crossing_R20_ekf.c twenty_crossing_R20_estimator.c twenty_crossing_R20_mhe.c twenty_crossing_R2_ekf.c twenty_crossing_R2_estimator.c twenty_crossing_R2_mhe.c twenty_crossing_R3_ekf.c twenty_crossing_R3_estimator.c twenty_crossing_R3_mhe.c twenty_crossing_R4_ekf.c twenty_crossing_R4_estimator.c twenty_crossing_R4_mhe.c twenty_crossing_R5_ekf.c twenty_crossing_R5_estimator.c twenty_crossing_R5_mhe.c twenty_crossing_R6_ekf.c twenty_crossing_R6_estimator.c twenty_crossing_R6_mhe.c twenty_crossing_R7_ekf.c twenty_crossing_R7_estimator.c twenty_crossing_R7_mhe.c twenty_crossing_R8_ekf.c twenty_crossing_R8_estimator.c twenty_crossing_R8_mhe.c twenty_crossing_R9_ekf.c twenty_crossing_R9_estimator.c twenty_crossing_R9_mhe.c twenty_crossing_nmpc.c twenty_crossing_qp.c twenty_crossing_station.c twenty_crossing_status.c twenty_crossing_timer.c
HEADERS = twenty_crossing_R10_ekf.h twenty_crossing_R10_ekf_functions.h twenty_crossing_R10_estimator.h twenty_crossing_R10_mhe.h twenty_crossing_R10_mhe_functions.h twenty_crossing_R11_ekf.h twenty_crossing_R11_ekf_functions.h twenty_crossing_R11_estimator.h twenty_crossing_R11_mhe.h twenty_crossing_R11_mhe_functions.h twenty_crossing_R12_ekf.h twenty_crossing_R12_ekf_functions.h twenty_crossing_R12_estimator.h twenty_crossing_R12_mhe.h twenty_crossing_R12_mhe_functions.h twenty_crossing_R13_ekf.h twenty_crossing_R13_ekf_functions.h twenty_crossing_R13_estimator.h twenty_crossing_R13_mhe.h twenty_crossing_R13_mhe_functions.h twenty_crossing_R14_ekf.h twenty_crossing_R14_ekf_functions.h twenty_crossing_R14_estimator.h twenty_crossing_R14_mhe.h twenty_crossing_R14_mhe_functions.h twenty_crossing_R15_ekf.h twenty_crossing_R15_ekf_functions.h twenty_crossing_R15_estimator.h twenty_crossing_R15_mhe.h twenty_crossing_R15_mhe_functions.h twenty_crossing_R16_ekf.h twenty_crossing_R16_ekf_functions.h twenty_crossing_R16_estimator.h twenty_crossing_R16_mhe.h twenty_crossing_R16_mhe_functions.h twenty_crossing_R17_ekf.h twenty_crossing_R17_ekf_functions.h twenty_crossing_R17_estimator.h twenty_crossing_R17_mhe.h twenty_crossing_R17_mhe_functions.h twenty_crossing_R18_ekf.h twenty_crossing_R18_ekf_functions.h twenty_crossing_R18_estimator.h twenty_crossing_R18_mhe.h twenty_crossing_R18_mhe_functions.h twenty_crossing_R19_ekf.h twenty_crossing_R19_ekf_functions.h twenty_crossing_R19_estimator.h twenty_crossing_R19_mhe.h twenty_crossing_R19_mhe_functions.h twenty_crossing_R1_ekf.h twenty_crossing_R1_ekf_functions.h twenty_crossing_R1_estimator.h twenty_crossing_R1_mhe.h twenty_crossing_R1_mhe_functions.h twenty_crossing_R20_ekf.h twenty_crossing_R20_ekf_functions.h twenty_crossing_R20_estimator.h twenty_crossing_R20_mhe.h twenty_crossing_R20_mhe_functions.h twenty_crossing_R2_ekf.h twenty_crossing_R2_ekf_functions.h twenty_crossing_R2_estimator.h twenty_crossing_R2_mhe.h twenty_crossing_R2_mhe_functions.h twenty_crossing_R3_ekf.h twenty_crossing_R3_ekf_functions.h twenty_crossing_R3_estimator.h twenty_crossing_R3_mhe.h twenty_crossing_R3_mhe_functions.h twenty_crossing_R4_ekf.h twenty_crossing_R4_ekf_functions.h twenty_crossing_R4_estimator.h twenty_crossing_R4_mhe.h twenty_crossing_R4_mhe_functions.h twenty_crossing_R5_ekf.h twenty_crossing_R5_ekf_functions.h twenty_crossing_R5_estimator.h twenty_crossing_R5_mhe.h twenty_crossing_R5_mhe_functions.h twenty_crossing_R6_ekf.h twenty_crossing_R6_ekf_functions.h twenty_crossing_R6_estimator.h twenty_crossing_R6_mhe.h twenty_crossing_R6_mhe_functions.h twenty_crossing_R7_ekf.h twenty_crossing_R7_ekf_functions.h twenty_crossing_R7_estimator.h twenty_crossing_R7_mhe.h twenty_crossing_R7_mhe_functions.h twenty_crossing_R8_ekf.h twenty_crossing_R8_ekf_functions.h twenty_crossing_R8_estimator.h twenty_crossing_R8_mhe.h twenty_crossing_R8_mhe_functions.h twenty_crossing_R9_ekf.h twenty_crossing_R9_ekf_functions.h twenty_crossing_R9_estimator.h twenty_crossing_R9_mhe.h twenty_crossing_R9_mhe_functions.h twenty_crossing_gate.h twenty_crossing_linalg.h twenty_crossing_modes.h twenty_crossing_nmpc.h twenty_crossing_nmpc_functions.h twenty_crossing_qp.h twenty_crossing_station.h twenty_crossing_status.h twenty_crossing_timer.h twenty_crossing_ekf_workspace.inc twenty_crossing_estimator_workspace.inc twenty_crossing_mhe_workspace.inc twenty_crossing_nmpc_workspace.inc twenty_crossing_qps_workspace.inc twenty_crossing_station_workspace.inc
OBJECTS = $(SOURCES:.c=.o)

all: libtwenty_crossing.a twenty_crossing_example

libtwenty_crossing.a: $(OBJECTS)
	$(AR) rcs $@ $^

%.o: %.c
	$(CC) $(CFLAGS) -c $< -o $@

twenty_crossing_example: main.c libtwenty_crossing.a
	$(CC) $(CFLAGS) main.c libtwenty_crossing.a -lm -o $@

install: libtwenty_crossing.a
	mkdir -p $(DESTDIR)$(PREFIX)/include/twenty_crossing $(DESTDIR)$(PREFIX)/lib
	cp $(HEADERS) $(DESTDIR)$(PREFIX)/include/twenty_crossing/
	cp libtwenty_crossing.a $(DESTDIR)$(PREFIX)/lib/

clean:
	rm -f $(OBJECTS) libtwenty_crossing.a twenty_crossing_example

.PHONY: all install clean
