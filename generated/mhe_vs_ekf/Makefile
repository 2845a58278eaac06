# Builds libmhe_vs_ekf.a and the example program; needs only a C99 compiler.
CC ?= cc
CFLAGS ?= -std=c99 -Wall -Wextra -pedantic -O2
SOURCES = mhe_vs_ekf_R1_ekf.c mhe_vs_ekf_R1_estimator.c mhe_vs_ekf_R1_mhe.c mhe_vs_ekf_R2_ekf.c mhe_vs_ekf_R2_estimator.c mhe_vs_ekf_R2_mhe.c mhe_vs_ekf_R3_ekf.c mhe_vs_ekf_R3_estimator.c mhe_vs_ekf_R3_mhe.c mhe_vs_ekf_nmpc.c mhe_vs_ekf_qp.c mhe_vs_ekf_station.c mhe_vs_ekf_status.c mhe_vs_ekf_timer.c
OBJECTS = $(SOURCES:.c=.o)

all: libmhe_vs_ekf.a mhe_vs_ekf_example

libmhe_vs_ekf.a: $(OBJECTS)
	$(AR) rcs $@ $^

%.o: %.c
	$(CC) $(CFLAGS) -c $< -o $@

mhe_vs_ekf_example: main.c libmhe_vs_ekf.a
	$(CC) $(CFLAGS) main.c libmhe_vs_ekf.a -lm -o $@

clean:
	rm -f $(OBJECTS) libmhe_vs_ekf.a mhe_vs_ekf_example

.PHONY: all clean
