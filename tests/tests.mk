# Per-test extra link inputs, included by the Makefile.
#   TEST_DEPS_test_<name> := files to link (archives, objects), built by make
#   TEST_LIBS_test_<name> := extra -l flags
# Plugin internals are available as $(BUILD)/<folder>/lib<name>.a.

# --- core (loader, task files, command) ---

# --- robots/libra ---
TEST_DEPS_test_libra_kinematics := $(BUILD)/robots/libra/liblibra.a
TEST_DEPS_test_libra_statics := $(BUILD)/robots/libra/liblibra.a
TEST_LIBS_test_libra_statics := -lglpk

# --- plugins/sim_box2d ---
