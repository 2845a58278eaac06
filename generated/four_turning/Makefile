# Builds libfour_turning.a and the example program four_turning_example; needs only a C99 compiler and libm.
#   make                          the library and the example (./four_turning_example --help for its options)
#   make CFLAGS="..."             other flags (keep -std=c99: no floating-point contraction)
#   make install PREFIX=/usr/local    the headers in PREFIX/include/four_turning, the library in PREFIX/lib
# A robot program: cc -std=c99 -I<this directory> robot.c libfour_turning.a -lm
CC ?= cc
AR ?= ar
CFLAGS ?= -std=c99 -Wall -Wextra -pedantic -O2
PREFIX ?= /usr/local
SOURCES = four_turning_A_ekf.c four_turning_A_estimator.c four_turning_A_mhe.c four_turning_B_ekf.c four_turning_B_estimator.c four_turning_B_mhe.c four_turning_C_ekf.c four_turning_C_estimator.c four_turning_C_mhe.c four_turning_D_ekf.c four_turning_D_estimator.c four_turning_D_mhe.c four_turning_nmpc.c four_turning_qp.c four_turning_station.c four_turning_status.c four_turning_timer.c
HEADERS = four_turning_A_ekf.h four_turning_A_ekf_functions.h four_turning_A_estimator.h four_turning_A_mhe.h four_turning_A_mhe_functions.h four_turning_B_ekf.h four_turning_B_ekf_functions.h four_turning_B_estimator.h four_turning_B_mhe.h four_turning_B_mhe_functions.h four_turning_C_ekf.h four_turning_C_ekf_functions.h four_turning_C_estimator.h four_turning_C_mhe.h four_turning_C_mhe_functions.h four_turning_D_ekf.h four_turning_D_ekf_functions.h four_turning_D_estimator.h four_turning_D_mhe.h four_turning_D_mhe_functions.h four_turning_gate.h four_turning_linalg.h four_turning_modes.h four_turning_nmpc.h four_turning_nmpc_functions.h four_turning_qp.h four_turning_station.h four_turning_status.h four_turning_timer.h four_turning_ekf_workspace.inc four_turning_estimator_workspace.inc four_turning_mhe_workspace.inc four_turning_nmpc_workspace.inc four_turning_qps_workspace.inc four_turning_station_workspace.inc
OBJECTS = $(SOURCES:.c=.o)

all: libfour_turning.a four_turning_example

libfour_turning.a: $(OBJECTS)
	$(AR) rcs $@ $^

%.o: %.c
	$(CC) $(CFLAGS) -c $< -o $@

four_turning_example: main.c libfour_turning.a
	$(CC) $(CFLAGS) main.c libfour_turning.a -lm -o $@

install: libfour_turning.a
	mkdir -p $(DESTDIR)$(PREFIX)/include/four_turning $(DESTDIR)$(PREFIX)/lib
	cp $(HEADERS) $(DESTDIR)$(PREFIX)/include/four_turning/
	cp libfour_turning.a $(DESTDIR)$(PREFIX)/lib/

clean:
	rm -f $(OBJECTS) libfour_turning.a four_turning_example

.PHONY: all install clean
