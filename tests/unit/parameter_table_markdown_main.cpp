// parameter_table_markdown            prints the parameter table (markdown)
// parameter_table_markdown --check F  exit 0 when F contains it verbatim, 1 otherwise
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

#include "tests/unit/parameter_table_markdown.hpp"

int main(int argc, char** argv) {
  const std::string table = params_doc::parameter_table_markdown();
  if (argc == 1) {
    std::cout << table;
    return 0;
  }
  if (argc == 3 && std::string(argv[1]) == "--check") {
    std::ifstream in(argv[2]);
    if (!in) {
      std::cerr << "cannot read " << argv[2] << "\n";
      return 1;
    }
    std::stringstream ss;
    ss << in.rdbuf();
    if (ss.str().find(table) != std::string::npos) return 0;
    std::cerr << argv[2] << " does not hold the table the registry generates; regenerate it with\n"
              << "  parameter_table_markdown (and paste it between the markers)\n";
    return 1;
  }
  std::cerr << "usage: parameter_table_markdown [--check FILE]\n";
  return 2;
}
