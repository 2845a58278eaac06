# Builds libpaper_sim_case2.a and the example program paper_sim_case2_example; needs only a C99 compiler and libm.
#   make                          the library and the example (./paper_sim_case2_example --help for its options)
#   make CFLAGS="..."             other flags (keep -std=c99: no floating-point contraction)
#   make install PREFIX=/usr/local    the headers in PREFIX/include/paper_sim_case2, the library in PREFIX/lib
# A robot program: cc -std=c99 -I<this directory> robot.c libpaper_sim_case2.a -lm
CC ?= cc
AR ?= ar
CFLAGS ?= -std=c99 -Wall -Wextra -pedantic -O2
PREFIX ?= /usr/local
SOURCES = paper_sim_case2_R1_ekf.c paper_sim_case2_R1_estimator.c paper_sim_case2_R1_mhe.c paper_sim_case2_R2_ekf.c paper_sim_case2_R2_estimator.c paper_sim_case2_R2_mhe.c paper_sim_case2_R3_ekf.c paper_sim_case2_R3_estimator.c paper_sim_case2_R3_mhe.c paper_sim_case2_nmpc.c paper_sim_case2_qp.c paper_sim_case2_station.c paper_sim_case2_status.c paper_sim_case2_timer.c
HEADERS = paper_sim_case2_R1_ekf.h paper_sim_case2_R1_ekf_functions.h paper_sim_case2_R1_estimator.h paper_sim_case2_R1_mhe.h paper_sim_case2_R1_mhe_functions.h paper_sim_case2_R2_ekf.h paper_sim_case2_R2_ekf_functions.h paper_sim_case2_R2_estimator.h paper_sim_case2_R2_mhe.h paper_sim_case2_R2_mhe_functions.h paper_sim_case2_R3_ekf.h paper_sim_case2_R3_ekf_functions.h paper_sim_case2_R3_estimator.h paper_sim_case2_R3_mhe.h paper_sim_case2_R3_mhe_functions.h paper_sim_case2_gate.h paper_sim_case2_linalg.h paper_sim_case2_modes.h paper_sim_case2_nmpc.h paper_sim_case2_nmpc_functions.h paper_sim_case2_qp.h paper_sim_case2_station.h paper_sim_case2_status.h paper_sim_case2_timer.h paper_sim_case2_ekf_workspace.inc paper_sim_case2_estimator_workspace.inc paper_sim_case2_mhe_workspace.inc paper_sim_case2_nmpc_workspace.inc paper_sim_case2_qps_workspace.inc paper_sim_case2_station_workspace.inc
OBJECTS = $(SOURCES:.c=.o)

all: libpaper_sim_case2.a paper_sim_case2_example

libpaper_sim_case2.a: $(OBJECTS)
	$(AR) rcs $@ $^

%.o: %.c
	$(CC) $(CFLAGS) -c $< -o $@

paper_sim_case2_example: main.c libpaper_sim_case2.a
	$(CC) $(CFLAGS) main.c libpaper_sim_case2.a -lm -o $@

install: libpaper_sim_case2.a
	mkdir -p $(DESTDIR)$(PREFIX)/include/paper_sim_case2 $(DESTDIR)$(PREFIX)/lib
	cp $(HEADERS) $(DESTDIR)$(PREFIX)/include/paper_sim_case2/
	cp libpaper_sim_case2.a $(DESTDIR)$(PREFIX)/lib/

clean:
	rm -f $(OBJECTS) libpaper_sim_case2.a paper_sim_case2_example

.PHONY: all install clean
