#pragma once
// A policy file is untrusted input (a hot-swapped torch:PATH): libtorch 1.13's
// reader trusts what a file says of itself, so a few lying bytes make it leak,
// allocate gigabytes or read past a buffer (fuzz/fuzz_policy_file.cpp). This
// check reads the archive first, without libtorch's unpickler, and refuses
// what libtorch would mishandle. Internal to policies/.
#include <string>

namespace swarm::policies::learn {

// Empty when PATH is a zip archive as libtorch writes one, else what is wrong
// with it (without its name):
//   - the central directory (and libtorch's zip64 end records, which must agree
//     with the plain ones) lies inside the file; every member is a file (no
//     directory), stored or deflated, unencrypted, inside the file, its sizes
//     plausible, its name unique (ignoring case, as libtorch's lookup does)
//     and in one folder;
//   - a version record of a format libtorch 1.13 reads (1 to 10);
//   - every pickle (data.pkl, constants.pkl, the TorchScript debug records)
//     walks to its STOP as libtorch's unpickler would, without an argument
//     running past its end, a pop below its MARK, an out-of-order memo or a
//     nesting deeper than 512; each tensor storage it names is a member at
//     least as large as the storage it declares, and each tensor lies inside
//     its storage;
//   - the TorchScript sources (code/*.py) are as libtorch's printer writes
//     them: a statement a line, no tabs, ';' or '\' outside strings, at most
//     100 nested brackets, unary operators or not / if / else a line, at most
//     200 columns of indentation, and in class bodies only what the printer
//     puts there (an untyped `x = 1`, a typed `__buffers__ : T`, ... crash
//     libtorch 1.13's importer). Members are classified by name ignoring case,
//     as libtorch finds them.
// What passes can still be refused by libtorch (a bad pickle, TorchScript that
// does not compile): that raises an exception, which callers catch.
std::string torch_archive_problem(const std::string& path);

// torch_archive_problem as std::invalid_argument("'PATH' is neither a swarm
// checkpoint nor a TorchScript module (WHAT)").
void check_torch_archive(const std::string& path);

}  // namespace swarm::policies::learn
