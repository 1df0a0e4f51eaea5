# Per-test extra link inputs, included by the Makefile.
#   TEST_DEPS_test_<name> := files to link (archives, objects), built by make
#   TEST_LIBS_test_<name> := extra -l flags
# Plugin internals are available as $(BUILD)/<folder>/lib<name>.a.

# --- core (loader, task files, command) ---

# --- robots/libra ---
TEST_DEPS_test_libra_kinematics := $(BUILD)/robots/libra/liblibra.a
TEST_DEPS_test_libra_statics := $(BUILD)/robots/libra/liblibra.a
TEST_LIBS_test_libra_statics := -lglpk
TEST_DEPS_test_libra_queries := $(BUILD)/robots/libra/liblibra.a
TEST_DEPS_test_libra_dynamic := $(BUILD)/robots/libra/liblibra.a
TEST_DEPS_test_libra_model_names := $(BUILD)/robots/libra/liblibra.a

# --- plugins/sim_box2d ---

# --- plugins/planner_bfs ---
TEST_DEPS_test_planner_bfs := $(BUILD)/plugins/planner_bfs/libplanner_bfs.a

# --- plugins/planner_astar ---
TEST_DEPS_test_planner_astar := $(BUILD)/plugins/planner_astar/libplanner_astar.a
TEST_LIBS_test_planner_astar := -lm

# --- plugins/planner_ga ---
TEST_DEPS_test_planner_ga := $(BUILD)/plugins/planner_ga/libplanner_ga.a
TEST_LIBS_test_planner_ga := -lm

# --- core broadcaster (LCM) ---
# test_lcm includes the lcm-gen headers, which the Makefile generates.
$(BUILD)/tests/test_lcm.o: | $(LCM_GEN_H)

# --- fuzz harnesses on the committed inputs (the LIBRA task reader, the GA's
# checkpoint blob reader) ---
TEST_DEPS_test_fuzz_inputs := $(BUILD)/robots/libra/liblibra.a \
    $(BUILD)/plugins/planner_ga/libplanner_ga.a
