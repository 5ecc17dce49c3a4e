// User commands script (executive/command_script.h).
#include "asv/executive/command_script.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  (void)asv::executive::ParseCommandScript(asv::fuzz::AsText(data, size), "fuzz.txt");
  return 0;
}
