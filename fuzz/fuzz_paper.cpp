// libFuzzer target: the reader of the paper's numbers (io/paper_file.hpp).
#include "fuzz_reader.hpp"
#include "io/paper_file.hpp"

PGBENCH_FUZZ_READER({ (void)pgbench::parse_paper_numbers(text, "fuzz"); })
