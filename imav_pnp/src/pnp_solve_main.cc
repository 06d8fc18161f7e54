// pnp_solve: PnP on JSON Lines from stdin, one result line per case on stdout (json_case.h).
//   pnp_solve --list-methods      one method name a line
//   pnp_solve --method M          solve every case with M
// A bad case gives {"ok": false, "error": ...} and the run goes on; exit 0 at the end of input,
// 2 for bad arguments or an unknown method.
#include <iostream>
#include <string>

#include "imav_pnp/json_case.h"

namespace {

int Usage(const std::string& problem) {
  std::cerr << "pnp_solve: " << problem << "\n"
            << "usage: pnp_solve --list-methods | pnp_solve --method M < cases.jsonl\n";
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  using imav::pnp::Method;
  if (argc == 2 && std::string(argv[1]) == "--list-methods") {
    for (Method m : imav::pnp::AllMethods()) std::cout << imav::pnp::MethodName(m) << "\n";
    return 0;
  }
  if (argc != 3 || std::string(argv[1]) != "--method") return Usage("expected --list-methods or --method M");
  Method method;
  if (!imav::pnp::ParseMethod(argv[2], &method)) {
    std::string known;
    for (Method m : imav::pnp::AllMethods()) known += " " + imav::pnp::MethodName(m);
    return Usage(std::string("unknown method '") + argv[2] + "' (known:" + known + ")");
  }
  std::string line;
  while (std::getline(std::cin, line)) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;  // blank lines are not cases
    std::cout << imav::pnp::SolveLine(method, line) << "\n";
    std::cout.flush();
  }
  return 0;
}
