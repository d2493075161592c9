# claw_bench: Clawpack classic's claw2 with our driver (driver.f90), for
# scripts/against_clawpack.sh. Clawpack's sources are not part of this repository: put the files
# README.md lists in CLAW_SRC (default ./src), then `make` (or `make CLAW_SRC=DIR`).
FC ?= gfortran
FFLAGS ?= -O3 -march=native
CLAW_SRC ?= src
BUILD ?= build
NAMES = claw2.f step2.f90 flux2.f90 inlinelimiter.f90 copyq2.f bc2.f rpn2_euler_4wave.f90 \
        rpt2_euler.f90
MISSING = $(filter-out $(wildcard $(addprefix $(CLAW_SRC)/,$(NAMES))),$(addprefix $(CLAW_SRC)/,$(NAMES)))
ifneq ($(MISSING),)
  ifeq ($(filter clean,$(MAKECMDGOALS)),)
    $(error bench/clawpack: CLAW_SRC=$(CLAW_SRC) lacks $(MISSING); README.md lists the files it must hold)
  endif
endif
OBJ = $(addprefix $(BUILD)/,$(addsuffix .o,$(NAMES))) $(BUILD)/driver.f90.o

claw_bench: $(OBJ)
	$(FC) $(FFLAGS) -o $@ $(OBJ)

$(BUILD)/%.o: $(CLAW_SRC)/%
	@mkdir -p $(BUILD)
	$(FC) $(FFLAGS) -c $< -o $@

$(BUILD)/driver.f90.o: driver.f90
	@mkdir -p $(BUILD)
	$(FC) $(FFLAGS) -J $(BUILD) -c $< -o $@

clean:
	rm -rf $(BUILD) claw_bench
.PHONY: clean
