# Builds libpaper_experiment.a and the example program paper_experiment_example; needs only a C99 compiler and libm.
#   make                          the library and the example (./paper_experiment_example --help for its options)
#   make CFLAGS="..."             other flags (keep -std=c99: no floating-point contraction)
#   make install PREFIX=/usr/local    the headers in PREFIX/include/paper_experiment, the library in PREFIX/lib
# A robot program: cc -std=c99 -I<this directory> robot.c libpaper_experiment.a -lm
CC ?= cc
AR ?= ar
CFLAGS ?= -std=c99 -Wall -Wextra -pedantic -O2
PREFIX ?= /usr/local
SOURCES = paper_experiment_R1_ekf.c paper_experiment_R1_estimator.c paper_experiment_R1_mhe.c paper_experiment_R2_ekf.c paper_experiment_R2_estimator.c paper_experiment_R2_mhe.c paper_experiment_nmpc.c paper_experiment_qp.c paper_experiment_station.c paper_experiment_status.c paper_experiment_timer.c
HEADERS = paper_experiment_R1_ekf.h paper_experiment_R1_ekf_functions.h paper_experiment_R1_estimator.h paper_experiment_R1_mhe.h paper_experiment_R1_mhe_functions.h paper_experiment_R2_ekf.h paper_experiment_R2_ekf_functions.h paper_experiment_R2_estimator.h paper_experiment_R2_mhe.h paper_experiment_R2_mhe_functions.h paper_experiment_gate.h paper_experiment_linalg.h paper_experiment_modes.h paper_experiment_nmpc.h paper_experiment_nmpc_functions.h paper_experiment_qp.h paper_experiment_station.h paper_experiment_status.h paper_experiment_timer.h paper_experiment_ekf_workspace.inc paper_experiment_estimator_workspace.inc paper_experiment_mhe_workspace.inc paper_experiment_nmpc_workspace.inc paper_experiment_qps_workspace.inc paper_experiment_station_workspace.inc
OBJECTS = $(SOURCES:.c=.o)

all: libpaper_experiment.a paper_experiment_example

libpaper_experiment.a: $(OBJECTS)
	$(AR) rcs $@ $^

%.o: %.c
	$(CC) $(CFLAGS) -c $< -o $@

paper_experiment_example: main.c libpaper_experiment.a
	$(CC) $(CFLAGS) main.c libpaper_experiment.a -lm -o $@

install: libpaper_experiment.a
	mkdir -p $(DESTDIR)$(PREFIX)/include/paper_experiment $(DESTDIR)$(PREFIX)/lib
	cp $(HEADERS) $(DESTDIR)$(PREFIX)/include/paper_experiment/
	cp libpaper_experiment.a $(DESTDIR)$(PREFIX)/lib/

clean:
	rm -f $(OBJECTS) libpaper_experiment.a paper_experiment_example

.PHONY: all install clean
