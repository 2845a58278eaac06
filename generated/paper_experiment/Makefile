# Builds libpaper_experiment.a and the example program; needs only a C99 compiler.
CC ?= cc
CFLAGS ?= -std=c99 -Wall -Wextra -pedantic -O2
SOURCES = paper_experiment_R1_ekf.c paper_experiment_R1_estimator.c paper_experiment_R1_mhe.c paper_experiment_R2_ekf.c paper_experiment_R2_estimator.c paper_experiment_R2_mhe.c paper_experiment_nmpc.c paper_experiment_qp.c paper_experiment_station.c paper_experiment_status.c paper_experiment_timer.c
OBJECTS = $(SOURCES:.c=.o)

all: libpaper_experiment.a paper_experiment_example

libpaper_experiment.a: $(OBJECTS)
	$(AR) rcs $@ $^

%.o: %.c
	$(CC) $(CFLAGS) -c $< -o $@

paper_experiment_example: main.c libpaper_experiment.a
	$(CC) $(CFLAGS) main.c libpaper_experiment.a -lm -o $@

clean:
	rm -f $(OBJECTS) libpaper_experiment.a paper_experiment_example

.PHONY: all clean
