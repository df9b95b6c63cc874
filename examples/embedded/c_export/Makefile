# The BARN-tuned controller in C: `make host` builds the loop with host_board.c (readings on
# stdin), `make m4` cross-compiles the controller and the navigator for a Cortex-M4F and prints
# their size, `make regen` exports the controller again from its .fis file (needs iaofc).
CC ?= cc
CFLAGS ?= -std=c99 -Wall -Wextra -Werror -pedantic -O2
ARM_CC ?= arm-none-eabi-gcc
ARM_FLAGS ?= -std=c99 -Wall -Wextra -Werror -pedantic -O2 -mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard
FIS ?= ../../../python/iaofc/data/barn/iaofc_barn.fis

host: host_demo

host_demo: main_loop.c navigator.c iaofc_barn.c host_board.c board.h navigator.h iaofc_barn.h
	$(CC) $(CFLAGS) -o $@ main_loop.c navigator.c iaofc_barn.c host_board.c -lm

m4: navigator.c iaofc_barn.c navigator.h iaofc_barn.h
	$(ARM_CC) $(ARM_FLAGS) -c navigator.c -o navigator.o
	$(ARM_CC) $(ARM_FLAGS) -c iaofc_barn.c -o iaofc_barn.o
	arm-none-eabi-size navigator.o iaofc_barn.o

regen:
	iaofc export-c $(FIS) --out . --real float

clean:
	rm -f host_demo *.o

.PHONY: host m4 regen clean
