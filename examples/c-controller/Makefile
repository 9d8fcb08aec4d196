# The C example: a computed-torque controller on the dynamics fishdyn emitted for tail.toml.
#
#   make            build ./controller from the committed tail.c and tail.h (C99 and libm only)
#   make run        build and run it (exit status 1 if the tracking error does not settle)
#   make generate   regenerate tail.c and tail.h with fishdyn (needs cargo; the test
#                   fishdyn/tests/codegen_c.rs fails when the committed files are stale)
#   make clean
#
# Warnings are errors: the emitted code and the example compile clean under all of these.

CC ?= cc
CFLAGS ?= -std=c99 -O2 -Wall -Wextra -Werror -pedantic -Wshadow -Wconversion \
	-Wmissing-prototypes -Wstrict-prototypes
LDLIBS = -lm
FISHDYN ?= cargo run --quiet --release --manifest-path ../../Cargo.toml -p fishdyn --

all: controller

controller: controller.o tail.o
	$(CC) $(CFLAGS) -o $@ controller.o tail.o $(LDLIBS)

controller.o: controller.c tail.h
	$(CC) $(CFLAGS) -c controller.c

tail.o: tail.c tail.h
	$(CC) $(CFLAGS) -c tail.c

run: controller
	./controller

generate:
	$(FISHDYN) codegen --lang c --module tail --geometry tail.toml -o tail.c

clean:
	rm -f controller controller.o tail.o

.PHONY: all run generate clean
