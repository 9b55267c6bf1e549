// Hostile policy files (a hot-swapped torch:PATH is untrusted input): the
// findings of the policy-file fuzzer (fuzz/fuzz_policy_file.cpp,
// `scripts/fuzz.sh SECONDS policy_file`) and of the review that went with it,
// each remade small by tests/data/policy_files/make.py. Each must be refused
// with a message naming the file and what is wrong, where before it crashed
// the process, hung it, leaked, or loaded a policy whose first act() threw
// (which kills swarm-agent). The valid seeds must still load and act.
#include <catch2/catch.hpp>

#include <filesystem>
#include <string>

#include "core/scenario.hpp"
#include "policies/policy.hpp"
#include "policies/torch_archive.hpp"
#include "sim/env.hpp"

namespace {

swarm::core::Scenario tiny() { return swarm::core::load_scenario_file(SWARM_SOURCE_DIR "/scenarios/tiny.yaml", {}); }

std::string hostile(const std::string& name) { return SWARM_SOURCE_DIR "/tests/data/policy_files/" + name; }

// Refused by make_policy, as swarm-agent calls it, naming the file and why.
void check_refused(const std::string& name, const std::string& why) {
  const std::string path = hostile(name);
  REQUIRE(std::filesystem::exists(path));
  for (const std::string kind : {"torch:", "torch-argmax:"})
    CHECK_THROWS_WITH(swarm::policies::make_policy(kind + path, tiny(), 0),
                      Catch::Contains("'" + path + "'") && Catch::Contains(why));
}

}  // namespace

TEST_CASE("Fuzz: TorchScript source that does not compile is refused naming the file", "[fuzz][policy_file]") {
  // libtorch's compiler throws its ErrorReport, not a c10::Error: it escaped
  // the loader's catch, and the refusal did not say which file.
  check_refused("bad_torchscript.pt", "is neither a swarm checkpoint nor a TorchScript module");
}

TEST_CASE("Fuzz: an archive without a version record is refused before libtorch opens it", "[fuzz][policy_file]") {
  // libtorch's PyTorchStreamReader throws from its constructor after opening
  // the zip, and never frees miniz's reader: a leak per refusal.
  check_refused("no_version.pt", "has no version record");
}

TEST_CASE("Fuzz: a zip member marked as a directory is refused", "[fuzz][policy_file]") {
  // The fuzzer's own 148-byte input. miniz "extracts" a directory without
  // writing a byte; libtorch parsed the uninitialised buffer as the version
  // and then leaked as above.
  check_refused("directory_member.pt", "member 'ts_good/version' is a directory");
}

TEST_CASE("Fuzz: a pickle string longer than its pickle is refused before libtorch allocates it",
          "[fuzz][policy_file]") {
  // A BINUNICODE length of 1476395012 in data.pkl: libtorch's unpickler
  // allocated and zeroed 1.4 GB before finding the file too short (23 s and
  // 1.98 GB resident under the fuzzer's build).
  check_refused("huge_string.pt", "its pickle 'mappo_policy.pt/data.pkl' ends inside an opcode");
}

TEST_CASE("Fuzz: a pickle named in another case is checked as libtorch finds it", "[fuzz][policy_file]") {
  // A string length past the end in a member named "data.pkL": libtorch's
  // zip lookup ignores case and unpickled it, while the check had passed it
  // over as no pickle (found by the third 10-minute run, whose input asked
  // for 4 GB; this one asks for 1.4 GB, as above).
  check_refused("huge_string_case.pt", "its pickle 'mappo_policy.pt/data.pkL' ends inside an opcode");
}

TEST_CASE("Fuzz: a class constant without a type is refused before libtorch's importer reads it",
          "[fuzz][policy_file]") {
  // `x = 1` in a class body: libtorch 1.13's ScriptTypeParser::
  // parseClassConstant reads the type annotation it lacks and segfaults.
  check_refused("class_constant.pt", "line 3 is a class statement libtorch's importer does not take: 'x = 1'");
}

TEST_CASE("Fuzz: a typed __buffers__ in a class body is refused before libtorch's importer reads it",
          "[fuzz][policy_file]") {
  // `__buffers__ : Tensor`: the importer takes the list it expects after
  // __buffers__ from an assignment that has none, and segfaults (found by the
  // second 10-minute run, after the untyped constant above was refused).
  check_refused("typed_buffers.pt", "line 3 is a class statement libtorch's importer does not take: '__buffers__ : Tensor'");
}

TEST_CASE("Fuzz: a record attribute its class does not declare is refused naming the file", "[fuzz][policy_file]") {
  // libtorch throws something other than a c10::Error ("Argument passed to
  // at() was not in the map."), which escaped the loader's catch and did not
  // say which file.
  check_refused("renamed_key.pt", "is neither a swarm checkpoint nor a TorchScript module");
}

TEST_CASE("Fuzz: a network tensor of another shape is refused at load, not at the first act",
          "[fuzz][policy_file]") {
  // libtorch's Module::load takes the file's tensor whatever its shape, so the
  // policy loaded and its first act() threw.
  check_refused("wrong_shape.pt", "tensor 'head.weight' has shape [4, 5], not [5, 4]");
}

TEST_CASE("Fuzz: a tensor whose strides reach past its storage is refused", "[fuzz][policy_file]") {
  // libtorch 1.13 rebuilds a tensor with the file's sizes and strides without
  // a bounds check; here its Module::load then refused to copy it into the
  // actor, with a message that did not name the file.
  check_refused("tensor_overrun.pt", "rebuilds a tensor that reaches past its storage (element 163 of 20)");
}

TEST_CASE("Fuzz: network widths out of range are refused before the networks are built", "[fuzz][policy_file]") {
  // hidden 1048576 in the swarm record: the actor was built that wide (a
  // 559 x 1048576 layer and its orthogonal initialisation) before loading
  // replaced it, past 8 GB and 110 s under the fuzzer's build.
  check_refused("huge_hidden.pt", "has a malformed swarm record (checkpoint's hidden 1048576 is outside 1..4096)");
}

TEST_CASE("Fuzz: network widths the file cannot hold are refused before the networks are built",
          "[fuzz][policy_file]") {
  // hidden 255 in a file whose weights are 4 wide: within range, so the
  // bound is the file itself (a width of 4096 and window of 64 would build
  // ~900 MB of layers for a file of kilobytes).
  check_refused("wide_hidden.pt", "claims networks of 143565 weights (hidden 255,4) but holds only 19130 bytes");
}

TEST_CASE("Fuzz: the valid fuzz seeds still load and act, the shipped policies pass the archive check",
          "[fuzz][policy_file]") {
  const auto s = tiny();
  swarm::sim::Env env(s);
  env.reset(3);
  for (const std::string seed : {"mappo_policy.pt", "ppo_policy.pt", "qmix_policy.pt", "mappo_checkpoint.pt",
                                 "torchscript_means.pt"}) {
    INFO(seed);
    auto policy = swarm::policies::make_policy("torch:" SWARM_SOURCE_DIR "/fuzz/corpus/policy_file/" + seed, s, 1);
    policy->reset(1);
    const int action = policy->act(env.observation(1));
    CHECK(action >= 0);
    CHECK(action <= 4);
  }
  for (const auto& entry : std::filesystem::directory_iterator(SWARM_SOURCE_DIR "/policies/trained"))
    if (entry.path().extension() == ".pt") {
      INFO(entry.path());
      CHECK_NOTHROW(swarm::policies::learn::check_torch_archive(entry.path().string()));
    }
}
