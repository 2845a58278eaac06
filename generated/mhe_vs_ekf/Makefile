# Builds libmhe_vs_ekf.a and the example program mhe_vs_ekf_example; needs only a C99 compiler and libm.
#   make                          the library and the example (./mhe_vs_ekf_example --help for its options)
#   make CFLAGS="..."             other flags (keep -std=c99: no floating-point contraction)
#   make install PREFIX=/usr/local    the headers in PREFIX/include/mhe_vs_ekf, the library in PREFIX/lib
# A robot program: cc -std=c99 -I<this directory> robot.c libmhe_vs_ekf.a -lm
CC ?= cc
AR ?= ar
CFLAGS ?= -std=c99 -Wall -Wextra -pedantic -O2
PREFIX ?= /usr/local
SOURCES = mhe_vs_ekf_R1_ekf.c mhe_vs_ekf_R1_estimator.c mhe_vs_ekf_R1_mhe.c mhe_vs_ekf_R2_ekf.c mhe_vs_ekf_R2_estimator.c mhe_vs_ekf_R2_mhe.c mhe_vs_ekf_R3_ekf.c mhe_vs_ekf_R3_estimator.c mhe_vs_ekf_R3_mhe.c mhe_vs_ekf_nmpc.c mhe_vs_ekf_qp.c mhe_vs_ekf_station.c mhe_vs_ekf_status.c mhe_vs_ekf_timer.c
HEADERS = mhe_vs_ekf_R1_ekf.h mhe_vs_ekf_R1_ekf_functions.h mhe_vs_ekf_R1_estimator.h mhe_vs_ekf_R1_mhe.h mhe_vs_ekf_R1_mhe_functions.h mhe_vs_ekf_R2_ekf.h mhe_vs_ekf_R2_ekf_functions.h mhe_vs_ekf_R2_estimator.h mhe_vs_ekf_R2_mhe.h mhe_vs_ekf_R2_mhe_functions.h mhe_vs_ekf_R3_ekf.h mhe_vs_ekf_R3_ekf_functions.h mhe_vs_ekf_R3_estimator.h mhe_vs_ekf_R3_mhe.h mhe_vs_ekf_R3_mhe_functions.h mhe_vs_ekf_gate.h mhe_vs_ekf_linalg.h mhe_vs_ekf_modes.h mhe_vs_ekf_nmpc.h mhe_vs_ekf_nmpc_functions.h mhe_vs_ekf_qp.h mhe_vs_ekf_station.h mhe_vs_ekf_status.h mhe_vs_ekf_timer.h mhe_vs_ekf_ekf_workspace.inc mhe_vs_ekf_estimator_workspace.inc mhe_vs_ekf_mhe_workspace.inc mhe_vs_ekf_nmpc_workspace.inc mhe_vs_ekf_qps_workspace.inc mhe_vs_ekf_station_workspace.inc
OBJECTS = $(SOURCES:.c=.o)

all: libmhe_vs_ekf.a mhe_vs_ekf_example

libmhe_vs_ekf.a: $(OBJECTS)
	$(AR) rcs $@ $^

%.o: %.c
	$(CC) $(CFLAGS) -c $< -o $@

mhe_vs_ekf_example: main.c libmhe_vs_ekf.a
	$(CC) $(CFLAGS) main.c libmhe_vs_ekf.a -lm -o $@

install: libmhe_vs_ekf.a
	mkdir -p $(DESTDIR)$(PREFIX)/include/mhe_vs_ekf $(DESTDIR)$(PREFIX)/lib
	cp $(HEADERS) $(DESTDIR)$(PREFIX)/include/mhe_vs_ekf/
	cp libmhe_vs_ekf.a $(DESTDIR)$(PREFIX)/lib/

clean:
	rm -f $(OBJECTS) libmhe_vs_ekf.a mhe_vs_ekf_example

.PHONY: all install clean
