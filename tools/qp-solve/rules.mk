# (Lives in tools/qp-solve/ because the Makefile includes tools/*/rules.mk;
# it serves tests/bench/qp/.)
# QP benchmark inputs: the qpbench VMC instance files, generated once into
# build/bench/ (about 41 MB each, never in git) and checked against the
# SHA-256 sums of /work/shared/qpbench/README.md (a warning, not an error,
# if they differ: the figures would then not compare with the peers').
QP_GEN := $(firstword $(wildcard ../shared/qpbench/gen_vmc_qp.py /work/shared/qpbench/gen_vmc_qp.py))
QP_IID_SHA := 08a264b677e578781df52740fd42d2a22dcb95ae4001331aeccc2688bd8e5b88
QP_TRAJ_SHA := 550ff6d6db56fe26dddfe8226513498185927f24c0e3afb5b4ca4d79e28265fe

ifneq ($(QP_GEN),)
build/bench/vmc_iid.txt: $(QP_GEN)
	@mkdir -p $(@D)
	python3 $(QP_GEN) --count 10000 --seed 20240601 --out $@.tmp --meta build/bench/vmc_iid.meta
	@sum=$$(sha256sum $@.tmp | cut -d' ' -f1); [ "$$sum" = "$(QP_IID_SHA)" ] || \
	  echo "WARNING: $@ sha256 $$sum differs from $(QP_IID_SHA) (qpbench README)"
	@mv $@.tmp $@
build/bench/vmc_traj.txt: $(QP_GEN)
	@mkdir -p $(@D)
	python3 $(QP_GEN) --mode traj --count 10000 --seed 20240601 --out $@.tmp --meta build/bench/vmc_traj.meta
	@sum=$$(sha256sum $@.tmp | cut -d' ' -f1); [ "$$sum" = "$(QP_TRAJ_SHA)" ] || \
	  echo "WARNING: $@ sha256 $$sum differs from $(QP_TRAJ_SHA) (qpbench README)"
	@mv $@.tmp $@
BENCH_EXTRA_DEPS += build/bench/vmc_iid.txt build/bench/vmc_traj.txt
else
$(info qp bench: gen_vmc_qp.py not found in ../shared/qpbench or /work/shared/qpbench; the QP benchmark will have no instances)
endif
