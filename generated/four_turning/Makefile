# Builds libfour_turning.a and the example program; needs only a C99 compiler.
CC ?= cc
CFLAGS ?= -std=c99 -Wall -Wextra -pedantic -O2
SOURCES = four_turning_A_ekf.c four_turning_A_estimator.c four_turning_A_mhe.c four_turning_B_ekf.c four_turning_B_estimator.c four_turning_B_mhe.c four_turning_C_ekf.c four_turning_C_estimator.c four_turning_C_mhe.c four_turning_D_ekf.c four_turning_D_estimator.c four_turning_D_mhe.c four_turning_nmpc.c four_turning_qp.c four_turning_station.c four_turning_status.c four_turning_timer.c
OBJECTS = $(SOURCES:.c=.o)

all: libfour_turning.a four_turning_example

libfour_turning.a: $(OBJECTS)
	$(AR) rcs $@ $^

%.o: %.c
	$(CC) $(CFLAGS) -c $< -o $@

four_turning_example: main.c libfour_turning.a
	$(CC) $(CFLAGS) main.c libfour_turning.a -lm -o $@

clean:
	rm -f $(OBJECTS) libfour_turning.a four_turning_example

.PHONY: all clean
