# Builds libturning_observer.a and the example program turning_observer_example; needs only a C99 compiler and libm.
#   make                          the library and the example (./turning_observer_example --help for its options)
#   make CFLAGS="..."             other flags (keep -std=c99: no floating-point contraction)
#   make install PREFIX=/usr/local    the headers in PREFIX/include/turning_observer, the library in PREFIX/lib
# A robot program: cc -std=c99 -I<this directory> robot.c libturning_observer.a -lm
CC ?= cc
AR ?= ar
CFLAGS ?= -std=c99 -Wall -Wextra -pedantic -O2
PREFIX ?= /usr/local
SOURCES = turning_observer_A1_ekf.c turning_observer_A1_estimator.c turning_observer_A1_mhe.c turning_observer_A2_ekf.c turning_observer_A2_estimator.c turning_observer_A2_mhe.c turning_observer_G3_ekf.c turning_observer_G3_estimator.c turning_observer_G3_mhe.c turning_observer_H_ekf.c turning_observer_H_estimator.c turning_observer_H_mhe.c turning_observer_N_ekf.c turning_observer_N_estimator.c turning_observer_N_mhe.c turning_observer_nmpc.c turning_observer_qp.c turning_observer_station.c turning_observer_status.c turning_observer_timer.c
HEADERS = turning_observer_A1_ekf.h turning_observer_A1_ekf_functions.h turning_observer_A1_estimator.h turning_observer_A1_mhe.h turning_observer_A1_mhe_functions.h turning_observer_A2_ekf.h turning_observer_A2_ekf_functions.h turning_observer_A2_estimator.h turning_observer_A2_mhe.h turning_observer_A2_mhe_functions.h turning_observer_G3_ekf.h turning_observer_G3_ekf_functions.h turning_observer_G3_estimator.h turning_observer_G3_mhe.h turning_observer_G3_mhe_functions.h turning_observer_H_ekf.h turning_observer_H_ekf_functions.h turning_observer_H_estimator.h turning_observer_H_mhe.h turning_observer_H_mhe_functions.h turning_observer_N_ekf.h turning_observer_N_ekf_functions.h turning_observer_N_estimator.h turning_observer_N_mhe.h turning_observer_N_mhe_functions.h turning_observer_gate.h turning_observer_linalg.h turning_observer_modes.h turning_observer_nmpc.h turning_observer_nmpc_functions.h turning_observer_qp.h turning_observer_station.h turning_observer_status.h turning_observer_timer.h turning_observer_ekf_workspace.inc turning_observer_estimator_workspace.inc turning_observer_mhe_workspace.inc turning_observer_nmpc_workspace.inc turning_observer_qps_workspace.inc turning_observer_station_workspace.inc
OBJECTS = $(SOURCES:.c=.o)

all: libturning_observer.a turning_observer_example

libturning_observer.a: $(OBJECTS)
	$(AR) rcs $@ $^

%.o: %.c
	$(CC) $(CFLAGS) -c $< -o $@

turning_observer_example: main.c libturning_observer.a
	$(CC) $(CFLAGS) main.c libturning_observer.a -lm -o $@

install: libturning_observer.a
	mkdir -p $(DESTDIR)$(PREFIX)/include/turning_observer $(DESTDIR)$(PREFIX)/lib
	cp $(HEADERS) $(DESTDIR)$(PREFIX)/include/turning_observer/
	cp libturning_observer.a $(DESTDIR)$(PREFIX)/lib/

clean:
	rm -f $(OBJECTS) libturning_observer.a turning_observer_example

.PHONY: all install clean
