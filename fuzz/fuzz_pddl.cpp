// readProblem (PDDL problem, symbolic/pddl.hpp). Property: the state it returns is valid, and
// writeProblem of it reads back equal.
#include "fuzz_common.hpp"
#include "tableclear/core/error.hpp"
#include "tableclear/symbolic/pddl.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace tableclear;
  const std::string input = fuzz::text(data, size);
  symbolic::State state;
  if (!fuzz::accepts([&] { state = symbolic::readProblem(input, "<fuzz>"); })) return 0;
  state.validate();  // InvalidArgument here escapes: an accepted state must be valid
  const symbolic::State again =
      symbolic::readProblem(symbolic::writeProblem(state), "<fuzz: written back>");
  fuzz::check(again == state, "readProblem(writeProblem(s)) != s");
  return 0;
}
