# The run-wide guards every layer may use: the memory budget, bounded reads of regular
# files, text made safe for a one-line message, and the error type of a bad input.
target_sources(tripla_core PRIVATE memory_budget.cpp message_text.cpp regular_file.cpp)
