# The shipped default database is exactly what its generator writes.
find_program(EMOLIP_PYTHON3 NAMES python3 REQUIRED)
add_test(NAME data_generator_check
  COMMAND ${EMOLIP_PYTHON3} ${PROJECT_SOURCE_DIR}/tools/gen_default_db.py --check
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
