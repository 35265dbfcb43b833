# qp-gen's files are byte-identical to those the QP figures were first
# measured with only if no multiply-add is fused (an FMA rounds once where
# the reference rounds twice): contraction off for its objects, in every mode.
$(OBJ_release)/tools/qp-gen/%.o $(OBJ_check)/tools/qp-gen/%.o: override CXX += -ffp-contract=off

# QP benchmark inputs (tests/bench/qp): two qp-gen files, generated into
# build/bench/ (about 41 MB each, never in git). The sums are those of the
# instance files the other solvers' published figures were measured on; a
# different sum is a warning, not an error (the figures would then not
# compare with theirs). tests/scripts/qp_gen_cli.sh checks the same sums.
QP_IID_SHA := 08a264b677e578781df52740fd42d2a22dcb95ae4001331aeccc2688bd8e5b88
QP_TRAJ_SHA := 550ff6d6db56fe26dddfe8226513498185927f24c0e3afb5b4ca4d79e28265fe

# $(1) file stem, $(2) extra qp-gen options, $(3) expected sha256
define QP_BENCH_FILE
build/bench/$(1).txt: $(BIN)/qp-gen
	@mkdir -p $$(@D)
	$(BIN)/qp-gen $(2) --count 10000 --seed 20240601 --out $$@.tmp --meta build/bench/$(1).meta
	@sum=$$$$(sha256sum $$@.tmp | cut -d' ' -f1); [ "$$$$sum" = "$(3)" ] || \
	  echo "WARNING: $$@ sha256 $$$$sum differs from $(3)"
	@mv $$@.tmp $$@
endef
$(eval $(call QP_BENCH_FILE,vmc_iid,,$(QP_IID_SHA)))
$(eval $(call QP_BENCH_FILE,vmc_traj,--mode traj,$(QP_TRAJ_SHA)))
BENCH_EXTRA_DEPS += build/bench/vmc_iid.txt build/bench/vmc_traj.txt
