# Builds libmixed_team.a and the example program mixed_team_example; needs only a C99 compiler and libm.
#   make                          the library and the example (./mixed_team_example --help for its options)
#   make CFLAGS="..."             other flags (keep -std=c99: no floating-point contraction)
#   make install PREFIX=/usr/local    the headers in PREFIX/include/mixed_team, the library in PREFIX/lib
# A robot program: cc -std=c99 -I<this directory> robot.c libmixed_team.a -lm
CC ?= cc
AR ?= ar
CFLAGS ?= -std=c99 -Wall -Wextra -pedantic -O2
PREFIX ?= /usr/local
SOURCES = mixed_team_A1_ekf.c mixed_team_A1_estimator.c mixed_team_A1_mhe.c mixed_team_A2_ekf.c mixed_team_A2_estimator.c mixed_team_A2_mhe.c mixed_team_G1_ekf.c mixed_team_G1_estimator.c mixed_team_G1_mhe.c mixed_team_G2_ekf.c mixed_team_G2_estimator.c mixed_team_G2_mhe.c mixed_team_nmpc.c mixed_team_qp.c mixed_team_station.c mixed_team_status.c mixed_team_timer.c
HEADERS = mixed_team_A1_ekf.h mixed_team_A1_ekf_functions.h mixed_team_A1_estimator.h mixed_team_A1_mhe.h mixed_team_A1_mhe_functions.h mixed_team_A2_ekf.h mixed_team_A2_ekf_functions.h mixed_team_A2_estimator.h mixed_team_A2_mhe.h mixed_team_A2_mhe_functions.h mixed_team_G1_ekf.h mixed_team_G1_ekf_functions.h mixed_team_G1_estimator.h mixed_team_G1_mhe.h mixed_team_G1_mhe_functions.h mixed_team_G2_ekf.h mixed_team_G2_ekf_functions.h mixed_team_G2_estimator.h mixed_team_G2_mhe.h mixed_team_G2_mhe_functions.h mixed_team_gate.h mixed_team_linalg.h mixed_team_modes.h mixed_team_nmpc.h mixed_team_nmpc_functions.h mixed_team_qp.h mixed_team_station.h mixed_team_status.h mixed_team_timer.h mixed_team_ekf_workspace.inc mixed_team_estimator_workspace.inc mixed_team_mhe_workspace.inc mixed_team_nmpc_workspace.inc mixed_team_qps_workspace.inc mixed_team_station_workspace.inc
OBJECTS = $(SOURCES:.c=.o)

all: libmixed_team.a mixed_team_example

libmixed_team.a: $(OBJECTS)
	$(AR) rcs $@ $^

%.o: %.c
	$(CC) $(CFLAGS) -c $< -o $@

mixed_team_example: main.c libmixed_team.a
	$(CC) $(CFLAGS) main.c libmixed_team.a -lm -o $@

install: libmixed_team.a
	mkdir -p $(DESTDIR)$(PREFIX)/include/mixed_team $(DESTDIR)$(PREFIX)/lib
	cp $(HEADERS) $(DESTDIR)$(PREFIX)/include/mixed_team/
	cp libmixed_team.a $(DESTDIR)$(PREFIX)/lib/

clean:
	rm -f $(OBJECTS) libmixed_team.a mixed_team_example

.PHONY: all install clean
