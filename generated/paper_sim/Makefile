# Builds libpaper_sim.a and the example program; needs only a C99 compiler.
CC ?= cc
CFLAGS ?= -std=c99 -Wall -Wextra -pedantic -O2
SOURCES = paper_sim_R1_ekf.c paper_sim_R1_estimator.c paper_sim_R1_mhe.c paper_sim_R2_ekf.c paper_sim_R2_estimator.c paper_sim_R2_mhe.c paper_sim_R3_ekf.c paper_sim_R3_estimator.c paper_sim_R3_mhe.c paper_sim_nmpc.c paper_sim_qp.c paper_sim_station.c paper_sim_status.c paper_sim_timer.c
OBJECTS = $(SOURCES:.c=.o)

all: libpaper_sim.a paper_sim_example

libpaper_sim.a: $(OBJECTS)
	$(AR) rcs $@ $^

%.o: %.c
	$(CC) $(CFLAGS) -c $< -o $@

paper_sim_example: main.c libpaper_sim.a
	$(CC) $(CFLAGS) main.c libpaper_sim.a -lm -o $@

clean:
	rm -f $(OBJECTS) libpaper_sim.a paper_sim_example

.PHONY: all clean
