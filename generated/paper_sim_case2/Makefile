# Builds libpaper_sim_case2.a and the example program; needs only a C99 compiler.
CC ?= cc
CFLAGS ?= -std=c99 -Wall -Wextra -pedantic -O2
SOURCES = paper_sim_case2_R1_ekf.c paper_sim_case2_R1_estimator.c paper_sim_case2_R1_mhe.c paper_sim_case2_R2_ekf.c paper_sim_case2_R2_estimator.c paper_sim_case2_R2_mhe.c paper_sim_case2_R3_ekf.c paper_sim_case2_R3_estimator.c paper_sim_case2_R3_mhe.c paper_sim_case2_nmpc.c paper_sim_case2_qp.c paper_sim_case2_station.c paper_sim_case2_status.c paper_sim_case2_timer.c
OBJECTS = $(SOURCES:.c=.o)

all: libpaper_sim_case2.a paper_sim_case2_example

libpaper_sim_case2.a: $(OBJECTS)
	$(AR) rcs $@ $^

%.o: %.c
	$(CC) $(CFLAGS) -c $< -o $@

paper_sim_case2_example: main.c libpaper_sim_case2.a
	$(CC) $(CFLAGS) main.c libpaper_sim_case2.a -lm -o $@

clean:
	rm -f $(OBJECTS) libpaper_sim_case2.a paper_sim_case2_example

.PHONY: all clean
