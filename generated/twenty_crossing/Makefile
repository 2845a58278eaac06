# Builds libtwenty_crossing.a and the example program; needs only a C99 compiler.
CC ?= cc
CFLAGS ?= -std=c99 -Wall -Wextra -pedantic -O2
SOURCES = twenty_crossing_R10_ekf.c twenty_crossing_R10_estimator.c twenty_crossing_R10_mhe.c twenty_crossing_R11_ekf.c twenty_crossing_R11_estimator.c twenty_crossing_R11_mhe.c twenty_crossing_R12_ekf.c twenty_crossing_R12_estimator.c twenty_crossing_R12_mhe.c twenty_crossing_R13_ekf.c twenty_crossing_R13_estimator.c twenty_crossing_R13_mhe.c twenty_crossing_R14_ekf.c twenty_crossing_R14_estimator.c twenty_crossing_R14_mhe.c twenty_crossing_R15_ekf.c twenty_crossing_R15_estimator.c twenty_crossing_R15_mhe.c twenty_crossing_R16_ekf.c twenty_crossing_R16_estimator.c twenty_crossing_R16_mhe.c twenty_crossing_R17_ekf.c twenty_crossing_R17_estimator.c twenty_crossing_R17_mhe.c twenty_crossing_R18_ekf.c twenty_crossing_R18_estimator.c twenty_crossing_R18_mhe.c twenty_crossing_R19_ekf.c twenty_crossing_R19_estimator.c twenty_crossing_R19_mhe.c twenty_crossing_R1_ekf.c twenty_crossing_R1_estimator.c twenty_crossing_R1_mhe.c twenty_crossing_R20_ekf.c twenty_crossing_R20_estimator.c twenty_crossing_R20_mhe.c twenty_crossing_R2_ekf.c twenty_crossing_R2_estimator.c twenty_crossing_R2_mhe.c twenty_crossing_R3_ekf.c twenty_crossing_R3_estimator.c twenty_crossing_R3_mhe.c twenty_crossing_R4_ekf.c twenty_crossing_R4_estimator.c twenty_crossing_R4_mhe.c twenty_crossing_R5_ekf.c twenty_crossing_R5_estimator.c twenty_crossing_R5_mhe.c twenty_crossing_R6_ekf.c twenty_crossing_R6_estimator.c twenty_crossing_R6_mhe.c twenty_crossing_R7_ekf.c twenty_crossing_R7_estimator.c twenty_crossing_R7_mhe.c twenty_crossing_R8_ekf.c twenty_crossing_R8_estimator.c twenty_crossing_R8_mhe.c twenty_crossing_R9_ekf.c twenty_crossing_R9_estimator.c twenty_crossing_R9_mhe.c twenty_crossing_nmpc.c twenty_crossing_qp.c twenty_crossing_station.c twenty_crossing_status.c twenty_crossing_timer.c
OBJECTS = $(SOURCES:.c=.o)

all: libtwenty_crossing.a twenty_crossing_example

libtwenty_crossing.a: $(OBJECTS)
	$(AR) rcs $@ $^

%.o: %.c
	$(CC) $(CFLAGS) -c $< -o $@

twenty_crossing_example: main.c libtwenty_crossing.a
	$(CC) $(CFLAGS) main.c libtwenty_crossing.a -lm -o $@

clean:
	rm -f $(OBJECTS) libtwenty_crossing.a twenty_crossing_example

.PHONY: all clean
