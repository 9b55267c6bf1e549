#include "policies/torch_archive.hpp"

#include <caffe2/serialize/inline_container.h>
#include <caffe2/serialize/versions.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <deque>
#include <fstream>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace swarm::policies::learn {

namespace {

// What is wrong, without the file's name (check_torch_archive adds it).
struct Refusal : std::runtime_error {
  using std::runtime_error::runtime_error;
};
[[noreturn]] void refuse(const std::string& what) { throw Refusal(what); }

std::uint64_t le(const char* p, int bytes) {
  std::uint64_t v = 0;
  for (int i = bytes - 1; i >= 0; --i) v = (v << 8) | static_cast<std::uint8_t>(p[i]);
  return v;
}

// ASCII lower case: miniz, libtorch's zip reader, finds members ignoring case.
std::string folded(std::string s) {
  for (auto& c : s)
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  return s;
}

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

class File {
 public:
  explicit File(const std::string& path) : in_(path, std::ios::binary) {
    if (!in_) refuse("it cannot be opened");
    in_.seekg(0, std::ios::end);
    const auto end = in_.tellg();
    if (end < 0) refuse("its size cannot be read");
    size_ = static_cast<std::uint64_t>(end);
  }
  std::uint64_t size() const { return size_; }
  // Callers check that [at, at + n) lies inside the file.
  std::string read(std::uint64_t at, std::uint64_t n) {
    std::string out(n, '\0');
    in_.clear();
    in_.seekg(static_cast<std::streamoff>(at));
    in_.read(out.data(), static_cast<std::streamsize>(n));
    if (!in_) refuse("it cannot be read");
    return out;
  }

 private:
  std::ifstream in_;
  std::uint64_t size_ = 0;
};

struct Member {
  std::string name;
  std::uint32_t method = 0;  // 0 stored, 8 deflated
  std::uint64_t packed = 0, unpacked = 0;
  std::uint64_t data = 0;  // where its bytes start
};

// Deflate packs at most ~1032:1; libtorch compresses only its TorchScript
// code and debug records, which are small.
constexpr std::uint64_t kMaxInflated = 64ull << 20;
constexpr std::uint64_t kMaxMembers = 65535;

struct Archive {
  std::string prefix;  // the folder every member is in, with its '/'
  std::vector<Member> members;
  std::map<std::string, std::size_t> by_name;  // folded name → index

  const Member* find(const std::string& name) const {
    const auto it = by_name.find(folded(name));
    return it == by_name.end() ? nullptr : &members[it->second];
  }
};

Archive read_directory(File& file) {
  const std::uint64_t size = file.size();
  if (size < 22) refuse("it is too short to be a zip archive");
  if (size >= 0xFFFFFFFFull) refuse("it is 4 GiB or more");
  // The end record: the last signature with 22 bytes after it, within the
  // last 64 KiB, as miniz finds it.
  const std::uint64_t tail_at = size > 22 + 65535 ? size - 22 - 65535 : 0;
  const std::string tail = file.read(tail_at, size - tail_at);
  std::uint64_t end = 0;
  bool found = false;
  for (std::uint64_t i = tail.size() - 22 + 1; i-- > 0;)
    if (le(tail.data() + i, 4) == 0x06054b50) {
      end = tail_at + i, found = true;
      break;
    }
  if (!found) refuse("it is not a zip archive (no end of central directory)");
  const std::string eocd = file.read(end, 22);
  if (end + 22 + le(eocd.data() + 20, 2) != size) refuse("bytes follow its zip end record");
  const std::uint64_t disk = le(eocd.data() + 4, 2), cd_disk = le(eocd.data() + 6, 2);
  const std::uint64_t count_here = le(eocd.data() + 8, 2), count = le(eocd.data() + 10, 2);
  const std::uint64_t cd_size = le(eocd.data() + 12, 4), cd_at = le(eocd.data() + 16, 4);
  if (disk != 0 || cd_disk != 0 || count_here != count) refuse("it is a multi-disk zip archive");
  if (count == 0xFFFF || cd_size == 0xFFFFFFFF || cd_at == 0xFFFFFFFF) refuse("it needs zip64 sizes");
  std::uint64_t directory_end = end;
  // libtorch writes zip64 end records as well, which miniz then reads
  // instead: they must say the same.
  if (end >= 20 + 56) {
    const std::string locator = file.read(end - 20, 20);
    if (le(locator.data(), 4) == 0x07064b50) {
      const std::uint64_t at = le(locator.data() + 8, 8);
      if (at > end - 20 || end - 20 - at < 56) refuse("its zip64 end record lies outside it");
      const std::string z = file.read(at, 56);
      if (le(z.data(), 4) != 0x06064b50) refuse("its zip64 end record is damaged");
      if (le(z.data() + 16, 4) != 0 || le(z.data() + 20, 4) != 0 || le(z.data() + 24, 8) != count ||
          le(z.data() + 32, 8) != count || le(z.data() + 40, 8) != cd_size || le(z.data() + 48, 8) != cd_at)
        refuse("its zip64 and zip end records disagree");
      directory_end = at;
    }
  }
  if (count == 0) refuse("the zip archive is empty");
  if (count > kMaxMembers) refuse("it has too many members");
  if (cd_at > directory_end || cd_size != directory_end - cd_at) refuse("its central directory lies outside it");
  const std::string cd = file.read(cd_at, cd_size);

  Archive archive;
  std::uint64_t p = 0;
  for (std::uint64_t i = 0; i < count; ++i) {
    if (cd.size() - p < 46 || le(cd.data() + p, 4) != 0x02014b50) refuse("its central directory is damaged");
    const char* h = cd.data() + p;
    Member m;
    const std::uint64_t flags = le(h + 8, 2);
    m.method = static_cast<std::uint32_t>(le(h + 10, 2));
    m.packed = le(h + 20, 4), m.unpacked = le(h + 24, 4);
    const std::uint64_t name_size = le(h + 28, 2), extra = le(h + 30, 2), comment = le(h + 32, 2);
    const std::uint64_t external = le(h + 38, 4), local = le(h + 42, 4);
    if (cd.size() - p - 46 < name_size + extra + comment) refuse("its central directory is damaged");
    m.name.assign(h + 46, name_size);
    p += 46 + name_size + extra + comment;
    const std::string shown = "member '" + m.name.substr(0, 80) + "'";
    if (m.name.empty() || m.name.find('\0') != std::string::npos) refuse("a member has an empty or binary name");
    // Flags beyond deflate's options, a data descriptor and UTF-8 names:
    // encryption, patch data, ... which miniz does not extract.
    if (flags & ~0x080Eull) refuse(shown + " has zip flags " + std::to_string(flags) + " (encrypted or patched)");
    // A directory (a name ending in '/', or MS-DOS's directory attribute):
    // miniz "extracts" it without writing a byte, and libtorch then reads
    // the buffer it allocated for it uninitialised.
    if (m.name.back() == '/' || (external & 0x10)) refuse(shown + " is a directory");
    if (m.packed == 0xFFFFFFFF || m.unpacked == 0xFFFFFFFF || local == 0xFFFFFFFF) refuse(shown + " needs zip64 sizes");
    if (m.method == 0) {
      if (m.packed != m.unpacked) refuse(shown + " is stored with two sizes");
    } else if (m.method == 8) {
      // miniz takes a member of no packed bytes as extracted, uninitialised;
      // deflate packs at most 1032:1.
      if (m.unpacked > kMaxInflated || m.unpacked > 1032 * m.packed)
        refuse(shown + " claims to inflate to " + std::to_string(m.unpacked) + " bytes");
    } else {
      refuse(shown + " uses zip method " + std::to_string(m.method) + " (libtorch reads stored or deflated)");
    }
    if (local > cd_at || cd_at - local < 30) refuse(shown + " lies outside the archive");
    const std::string header = file.read(local, 30);
    if (le(header.data(), 4) != 0x04034b50) refuse(shown + " has a damaged local header");
    m.data = local + 30 + le(header.data() + 26, 2) + le(header.data() + 28, 2);
    if (m.data > cd_at || cd_at - m.data < m.packed) refuse(shown + " runs past the archive's data");
    if (!archive.by_name.emplace(folded(m.name), archive.members.size()).second)
      refuse("it holds " + shown + " twice (names are compared ignoring case)");
    archive.members.push_back(std::move(m));
  }
  if (p != cd.size()) refuse("its central directory is damaged");
  const std::string& first = archive.members.front().name;
  const auto slash = first.find('/');
  if (slash == std::string::npos || slash == 0) refuse("its first member is not in a folder (not a libtorch archive)");
  archive.prefix = first.substr(0, slash + 1);
  for (const auto& m : archive.members)
    if (m.name.compare(0, archive.prefix.size(), archive.prefix) != 0 || m.name.size() == archive.prefix.size())
      refuse("member '" + m.name.substr(0, 80) + "' is outside the archive's folder " + archive.prefix);
  return archive;
}

// libtorch's format version: ".data/version" or else "version", decimal.
void check_version(File& file, const Archive& archive) {
  const Member* v = archive.find(archive.prefix + ".data/version");
  if (!v) v = archive.find(archive.prefix + "version");
  if (!v) refuse("it has no version record (not a libtorch archive)");
  if (v->method != 0 || v->unpacked == 0 || v->unpacked > 32) refuse("its version record is malformed");
  const std::string text = file.read(v->data, v->unpacked);
  std::uint64_t version = 0;
  std::size_t i = 0;
  for (; i < text.size() && text[i] >= '0' && text[i] <= '9' && version < 1000000; ++i)
    version = version * 10 + static_cast<std::uint64_t>(text[i] - '0');
  for (std::size_t j = i; j < text.size(); ++j)
    if (text[j] != '\n' && text[j] != '\r' && text[j] != ' ') refuse("its version record is malformed");
  if (i == 0) refuse("its version record is malformed");
  if (version < caffe2::serialize::kMinSupportedFileFormatVersion ||
      version > caffe2::serialize::kMaxSupportedFileFormatVersion)
    refuse("it is of libtorch format version " + std::to_string(version) + ", this build reads " +
           std::to_string(caffe2::serialize::kMinSupportedFileFormatVersion) + " to " +
           std::to_string(caffe2::serialize::kMaxSupportedFileFormatVersion));
}

// ---- The pickles, walked as libtorch 1.13's Unpickler walks them. ----

// c10::ScalarType values and their sizes, for the storages a policy can hold
// (no complex or quantized types).
int item_size(std::int64_t scalar_type) {
  switch (scalar_type) {
    case 0: case 1: case 11: return 1;  // Byte, Char, Bool
    case 2: case 5: case 15: return 2;  // Short, Half, BFloat16
    case 3: case 6: return 4;           // Int, Float
    case 4: case 7: return 8;           // Long, Double
    default: return 0;
  }
}

struct Node {
  enum Kind { kOther, kInt, kStr, kTuple, kTensor } kind = kOther;
  std::int64_t number = 0;    // kInt
  std::string text;           // kStr
  std::vector<Node*> items;   // kTuple
  std::int64_t bytes = 0;     // kTensor: its storage's bytes
  int itemsize = 0;           // kTensor
  int depth = 0;              // nesting below it
  std::vector<Node*> parents; // containers holding it, to carry a deeper depth up
};

// libtorch frees and copies nested values recursively: a deep enough nesting
// overflows its stack.
constexpr int kMaxDepth = 512;

class PickleWalk {
 public:
  // `storage`: the members a persistent id "storage" key names, or none.
  PickleWalk(const std::string& bytes, const Archive& archive, std::string storage_folder)
      : bytes_(bytes), archive_(archive), storage_folder_(std::move(storage_folder)) {}

  void run() {
    if (next() != '\x80' || byte() != 2) refuse("does not start as a protocol-2 pickle");
    for (;;) {
      const char op = next();
      switch (op) {
        case '.': return;                                              // STOP
        case '(': marks_.push_back(stack_.size()); break;              // MARK
        case ')': push(make(Node::kTuple)); break;                     // EMPTY_TUPLE
        case ']': case '}': push(make(Node::kOther)); break;           // EMPTY_LIST, EMPTY_DICT
        case 'N': case '\x88': case '\x89': push(make(Node::kOther)); break;  // NONE, NEWTRUE, NEWFALSE
        case 'K': push_int(static_cast<std::int64_t>(le(take(1), 1))); break;  // BININT1
        case 'M': push_int(static_cast<std::int64_t>(le(take(2), 2))); break;  // BININT2
        case 'J': push_int(static_cast<std::int32_t>(static_cast<std::uint32_t>(le(take(4), 4)))); break;
        case '\x8a': {                                                 // LONG1
          if (byte() != 8) refuse("has a LONG1 that is not 8 bytes");
          push_int(static_cast<std::int64_t>(le(take(8), 8)));
        } break;
        case 'G': take(8), push(make(Node::kOther)); break;            // BINFLOAT
        case 'X': {                                                    // BINUNICODE
          const auto n = le(take(4), 4);
          Node* s = make(Node::kStr);
          s->text.assign(take(n), n);
          push(s);
        } break;
        case 'q': put(le(take(1), 1)); break;                          // BINPUT
        case 'r': put(le(take(4), 4)); break;                          // LONG_BINPUT
        case 'h': get(le(take(1), 1)); break;                          // BINGET
        case 'j': get(le(take(4), 4)); break;                          // LONG_BINGET
        case 't': push(container(Node::kTuple, pop_to_mark())); break; // TUPLE
        case '\x85': case '\x86': case '\x87': {                       // TUPLE1..3
          std::vector<Node*> items(static_cast<std::size_t>(op - '\x85' + 1));
          for (auto it = items.rbegin(); it != items.rend(); ++it) *it = pop();
          push(container(Node::kTuple, std::move(items)));
        } break;
        case 'l': push(container(Node::kOther, pop_to_mark())); break; // LIST
        case 'd': push(container(Node::kOther, pop_pairs())); break;   // DICT
        case 'e': case 'u': {                                          // APPENDS, SETITEMS
          auto items = op == 'u' ? pop_pairs() : pop_to_mark();
          if (stack_.size() <= floor()) refuse("appends to nothing");
          for (Node* item : items) adopt(stack_.back(), item);
        } break;
        case 'c': global(); break;                                     // GLOBAL
        case '\x81': pop(); break;                                     // NEWOBJ: libtorch drops the args only
        case 'b': case 'R': reduce(); break;                           // BUILD, REDUCE
        case 'Q': persistent_id(); break;                              // BINPERSID
        default:
          refuse("uses pickle opcode " + std::to_string(static_cast<std::uint8_t>(op)) +
                 ", which libtorch does not read");
      }
    }
  }

 private:
  char next() { return *take(1); }
  int byte() { return static_cast<std::uint8_t>(*take(1)); }
  const char* take(std::uint64_t n) {
    if (n > bytes_.size() - at_) refuse("ends inside an opcode (at byte " + std::to_string(at_) + ")");
    const char* p = bytes_.data() + at_;
    at_ += n;
    return p;
  }
  std::string line() {
    const auto newline = bytes_.find('\n', at_);
    if (newline == std::string::npos) refuse("has a GLOBAL without its end of line");
    std::string text = bytes_.substr(at_, newline - at_);
    at_ = newline + 1;
    for (char c : text)
      if (!(c == '_' || c == '.' || (c >= '0' && c <= '9') || (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z')))
        refuse("has a GLOBAL that is not a Python name");
    return text;
  }

  Node* make(Node::Kind kind) {
    nodes_.emplace_back();
    nodes_.back().kind = kind;
    return &nodes_.back();
  }
  Node* container(Node::Kind kind, std::vector<Node*> items) {
    Node* n = make(kind);
    for (Node* item : items) adopt(n, item);
    if (kind == Node::kTuple) n->items = std::move(items);
    return n;
  }
  // `child` goes into `parent`, which is then at least one deeper.
  void adopt(Node* parent, Node* child) {
    child->parents.push_back(parent);
    std::vector<std::pair<Node*, int>> work{{parent, child->depth + 1}};
    while (!work.empty()) {
      auto [n, depth] = work.back();
      work.pop_back();
      if (n->depth >= depth) continue;
      if (depth > kMaxDepth) refuse("nests values more than " + std::to_string(kMaxDepth) + " deep");
      n->depth = depth;
      for (Node* p : n->parents) work.emplace_back(p, depth + 1);
    }
  }

  void push(Node* n) { stack_.push_back(n); }
  void push_int(std::int64_t v) {
    Node* n = make(Node::kInt);
    n->number = v;
    push(n);
  }
  // The lowest slot a plain pop may take: a MARK is only undone by the
  // opcodes that pop to it (libtorch would read past its stack otherwise).
  std::size_t floor() const { return marks_.empty() ? 0 : marks_.back(); }
  Node* pop() {
    if (stack_.size() <= floor()) refuse("pops an empty stack (at byte " + std::to_string(at_) + ")");
    Node* n = stack_.back();
    stack_.pop_back();
    return n;
  }
  std::vector<Node*> pop_to_mark() {
    if (marks_.empty()) refuse("closes a MARK it never opened");
    const std::size_t start = marks_.back();
    marks_.pop_back();
    std::vector<Node*> items(stack_.begin() + static_cast<std::ptrdiff_t>(start), stack_.end());
    stack_.resize(start);
    return items;
  }
  std::vector<Node*> pop_pairs() {
    auto items = pop_to_mark();
    if (items.size() % 2 != 0) refuse("builds a dict from an odd number of values");
    return items;
  }
  // libtorch's memo: a BINPUT to id k writes slot k, padding with empties
  // before it; a file that libtorch wrote numbers them 0, 1, 2, ...
  void put(std::uint64_t id) {
    if (stack_.size() <= floor()) refuse("memoizes an empty stack");
    if (id != memo_.size()) refuse("memoizes out of order (id " + std::to_string(id) + ")");
    memo_.push_back(stack_.back());
  }
  void get(std::uint64_t id) {
    if (id >= memo_.size()) refuse("reads memo " + std::to_string(id) + ", which was never written");
    push(memo_[id]);
  }

  // GLOBAL pushes, as libtorch does, an int: a scalar type for "torch
  // <T>Storage", or the index of the function BUILD and REDUCE call.
  void global() {
    const std::string module = line(), name = line();
    if (module == "torch" && ends_with(name, "Storage")) {
      static const std::map<std::string, std::int64_t> kTypes = {
          {"ByteStorage", 0}, {"CharStorage", 1},  {"ShortStorage", 2}, {"IntStorage", 3},
          {"LongStorage", 4}, {"HalfStorage", 5},  {"FloatStorage", 6}, {"DoubleStorage", 7},
          {"BoolStorage", 11}, {"BFloat16Storage", 15}};
      const auto it = kTypes.find(name);
      if (it == kTypes.end()) refuse("has tensors of type torch." + name + ", which a policy does not use");
      push_int(it->second);
      return;
    }
    if (module == "torch" && name != "device") refuse("names torch." + name + ", which a policy does not use");
    globals_.push_back(module + "." + name);
    push_int(static_cast<std::int64_t>(globals_.size() - 1));
  }

  void reduce() {
    Node* argument = pop();
    Node* function = pop();
    if (function->kind != Node::kInt || function->number < 0 ||
        static_cast<std::uint64_t>(function->number) >= globals_.size())
      refuse("calls something that is not a global it named");
    const std::string& name = globals_[static_cast<std::size_t>(function->number)];
    if (name == "torch._utils._rebuild_qtensor") refuse("holds a quantized tensor, which a policy does not use");
    Node* result = make(Node::kOther);
    if (name == "torch._utils._rebuild_tensor_v2") {
      check_tensor(argument);
      result->kind = Node::kTensor;
      result->bytes = argument->items[0]->bytes;
      result->itemsize = argument->items[0]->itemsize;
    }
    adopt(result, argument);
    push(result);
  }

  // _rebuild_tensor_v2(storage, offset, size, stride, ...): every element the
  // tensor can address lies inside its storage.
  void check_tensor(const Node* args) {
    auto ints = [](const Node* n) {
      if (n->kind != Node::kTuple) refuse("rebuilds a tensor with a size or stride that is not a tuple");
      std::vector<std::int64_t> v;
      for (const Node* item : n->items) {
        if (item->kind != Node::kInt) refuse("rebuilds a tensor with a size or stride that is not an int");
        v.push_back(item->number);
      }
      return v;
    };
    if (args->kind != Node::kTuple || args->items.size() < 5 || args->items[0]->kind != Node::kTensor ||
        args->items[1]->kind != Node::kInt)
      refuse("rebuilds a tensor from arguments that are not (storage, offset, size, stride, ...)");
    const Node* storage = args->items[0];
    const std::int64_t offset = args->items[1]->number;
    const auto size = ints(args->items[2]), stride = ints(args->items[3]);
    if (size.size() != stride.size() || offset < 0) refuse("rebuilds a tensor with a bad offset, size or stride");
    std::int64_t last = offset;
    bool empty = false;
    for (std::size_t i = 0; i < size.size(); ++i) {
      if (size[i] < 0 || stride[i] < 0) refuse("rebuilds a tensor with a negative size or stride");
      if (size[i] == 0) empty = true;
    }
    if (empty) return;
    for (std::size_t i = 0; i < size.size(); ++i) {
      std::int64_t step = 0;
      if (__builtin_mul_overflow(size[i] - 1, stride[i], &step) || __builtin_add_overflow(last, step, &last))
        refuse("rebuilds a tensor larger than any storage");
    }
    // elements 0 .. last of the storage, each itemsize bytes
    if (last >= storage->bytes / storage->itemsize)
      refuse("rebuilds a tensor that reaches past its storage (element " + std::to_string(last) + " of " +
             std::to_string(storage->bytes / storage->itemsize) + ")");
  }

  // ("storage", scalar type, key, device, numel): a member of the archive at
  // least numel · itemsize bytes long, which libtorch takes as the storage.
  void persistent_id() {
    const Node* id = pop();
    if (storage_folder_.empty()) refuse("names a tensor storage where none belongs");
    if (id->kind != Node::kTuple || id->items.size() < 5 || id->items[0]->kind != Node::kStr ||
        id->items[0]->text != "storage" || id->items[1]->kind != Node::kInt || id->items[2]->kind != Node::kStr ||
        id->items[3]->kind != Node::kStr || id->items[4]->kind != Node::kInt)
      refuse("has a persistent id that is not (\"storage\", type, key, device, numel)");
    const int itemsize = item_size(id->items[1]->number);
    if (itemsize == 0)
      refuse("has a storage of scalar type " + std::to_string(id->items[1]->number) + ", which a policy does not use");
    const std::string& key = id->items[2]->text;
    const std::int64_t numel = id->items[4]->number;
    const Member* record = archive_.find(storage_folder_ + key);
    if (!record) refuse("names storage '" + key.substr(0, 80) + "', which the archive lacks");
    if (numel < 0 || static_cast<std::uint64_t>(numel) > record->unpacked / static_cast<std::uint64_t>(itemsize))
      refuse("declares storage '" + key.substr(0, 80) + "' of " + std::to_string(numel) +
             " elements, but its record holds " + std::to_string(record->unpacked) + " bytes");
    Node* storage = make(Node::kTensor);
    storage->bytes = numel * itemsize;
    storage->itemsize = itemsize;
    push(storage);
  }

  const std::string& bytes_;
  const Archive& archive_;
  std::string storage_folder_;
  std::uint64_t at_ = 0;
  std::deque<Node> nodes_;
  std::vector<Node*> stack_, memo_;
  std::vector<std::size_t> marks_;
  std::vector<std::string> globals_;
};

// ---- The TorchScript source libtorch compiles as it loads. ----

bool is_name_start(char c) { return c == '_' || (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z'); }
bool is_name_char(char c) { return is_name_start(c) || (c >= '0' && c <= '9'); }

// A "..." literal without escapes from s[i]: the index after it, or npos.
std::size_t string_literal(const std::string& s, std::size_t i) {
  if (i >= s.size() || s[i] != '"') return std::string::npos;
  const std::size_t close = s.find('"', i + 1);
  if (close == std::string::npos || s.find('\\', i + 1) < close) return std::string::npos;
  return close + 1;
}

// Exactly `[]`, `["a", "b"]` or `["a", "b", ]` from s[i] to the end.
bool string_list(const std::string& s, std::size_t i) {
  if (i >= s.size() || s[i] != '[') return false;
  ++i;
  while (i < s.size() && s[i] != ']') {
    i = string_literal(s, i);
    if (i == std::string::npos) return false;
    if (s.compare(i, 2, ", ") == 0) i += 2;
    else if (i >= s.size() || s[i] != ']') return false;
  }
  return i + 1 == s.size();
}

// A statement of a class body, as libtorch's printer writes them, and no
// other: the importer (1.13) segfaults on several others, each found by
// fuzz/fuzz_policy_file.cpp or tried after it: an untyped `x = 1`,
// `__buffers__ : Tensor` or `__parameters__ : T` (a type where it reads a
// list), `__annotations__["a"] : T`, `__forward_hooks__ : T`.
bool class_statement(const std::string& statement, bool enumeration) {
  if (statement.compare(0, 4, "def ") == 0) return true;
  std::size_t n = 0;
  while (n < statement.size() && is_name_char(statement[n])) ++n;
  if (n == 0 || !is_name_start(statement[0])) return false;
  const std::string name = statement.substr(0, n);
  const bool dunder = name.size() > 4 && name.compare(0, 2, "__") == 0 && name.compare(name.size() - 2, 2, "__") == 0;
  if (enumeration) return !dunder && statement.compare(n, 3, " = ") == 0 && statement.size() > n + 3;
  if (name == "__parameters__" || name == "__buffers__" || name == "__forward_hooks__" ||
      name == "__forward_pre_hooks__")
    return statement.compare(n, 3, " = ") == 0 && string_list(statement, n + 3);
  if (name == "__annotations__") {
    if (statement == "__annotations__ = []") return true;
    const std::size_t key_end = string_literal(statement, n + 1);
    return statement.compare(n, 1, "[") == 0 && key_end != std::string::npos &&
           statement.compare(key_end, 4, "] = ") == 0 && statement.size() > key_end + 4;
  }
  // name : Type, or name : Final[Type] = value
  return !dunder && statement.compare(n, 3, " : ") == 0 && statement.size() > n + 3;
}

// Source as libtorch's printer writes it: one statement a line, spaces, no
// tabs, semicolons or backslashes outside its one-line string literals, and
// brackets, unary operators, not / if / else and blocks nested shallowly (its
// recursive parser overflows the stack otherwise). In a class body only what the printer
// writes there (class_statement). A class-level assignment without a type
// (`x = 1`) crashes libtorch 1.13's importer, ScriptTypeParser::
// parseClassConstant reading the type it lacks: found by
// fuzz/fuzz_policy_file.cpp.
void check_code(const std::string& text) {
  constexpr int kMaxNesting = 100;
  int class_indent = -1, body_indent = -1, depth = 0, line_number = 0;
  bool enumeration = false;  // an Enum's body is its `NAME = value` members
  std::size_t at = 0;
  while (at < text.size()) {
    const std::size_t end = std::min(text.find('\n', at), text.size());
    const std::string line = text.substr(at, end - at);
    at = end + 1;
    ++line_number;
    const std::string where = "line " + std::to_string(line_number);
    const int depth_before = depth;  // > 0: this line continues a bracketed expression
    int run = 0;                     // unary operators in a row
    char quote = 0;
    for (std::size_t i = 0; i < line.size(); ++i) {
      const char c = line[i];
      if (static_cast<unsigned char>(c) < 0x20) refuse(where + " has a control character");
      if (quote) {
        if (c == '\\') ++i;
        else if (c == quote) quote = 0;
        continue;
      }
      if (c == '"' || c == '\'') quote = c;
      else if (c == ';' || c == '\\') refuse(where + " has a '" + std::string(1, c) + "' outside a string");
      else if (c == '(' || c == '[' || c == '{') ++depth;
      else if ((c == ')' || c == ']' || c == '}') && --depth < 0) refuse(where + " closes a bracket it never opened");
      if (depth > kMaxNesting) refuse(where + " nests brackets more than " + std::to_string(kMaxNesting) + " deep");
      if (c == '-' || c == '+' || c == '~') ++run;
      else if (c != ' ') run = 0;
      if (run > kMaxNesting) refuse(where + " chains more than " + std::to_string(kMaxNesting) + " unary operators");
    }
    if (quote) refuse(where + " has a string that does not end on its line");
    const std::size_t first = line.find_first_not_of(' ');
    if (first == std::string::npos) continue;  // blank
    // Blocks and `not` / `if ... else` recurse in the parser as brackets do.
    if (first > 2 * kMaxNesting)
      refuse(where + " is indented more than " + std::to_string(2 * kMaxNesting) + " columns");
    int keywords = 0;
    for (std::size_t i = 0; i < line.size();) {
      std::size_t j = i;
      while (j < line.size() && is_name_char(line[j])) ++j;
      if (j == i) {
        ++i;
        continue;
      }
      const std::string word = line.substr(i, j - i);
      if ((word == "not" || word == "if" || word == "else") && ++keywords > kMaxNesting)
        refuse(where + " has more than " + std::to_string(kMaxNesting) + " not / if / else");
      i = j;
    }
    const int indent = static_cast<int>(first);
    const std::string statement = line.substr(first);
    if (depth_before > 0) continue;
    if (class_indent >= 0 && indent <= class_indent) class_indent = -1, body_indent = -1;
    if (statement.compare(0, 6, "class ") == 0) {
      class_indent = indent;
      enumeration = ends_with(statement, "(Enum):");
      continue;
    }
    if (class_indent < 0) continue;
    if (body_indent < 0) body_indent = indent;
    if (indent != body_indent) continue;  // inside a method
    if (!class_statement(statement, enumeration))
      refuse(where + " is a class statement libtorch's importer does not take: '" + statement.substr(0, 60) + "'");
  }
}

void check_pickles(File& file, const Archive& archive, const std::string& path) {
  std::unique_ptr<caffe2::serialize::PyTorchStreamReader> reader;  // for deflated members only
  for (const auto& m : archive.members) {
    // By name ignoring case, as libtorch finds them: a "data.pkL" is its data.pkl.
    const std::string name = folded(m.name);
    const bool pickle = ends_with(name, ".pkl"), debug = ends_with(name, ".debug_pkl");
    const bool code = ends_with(name, ".py");
    if (!pickle && !debug && !code) continue;
    std::string bytes;
    if (m.method == 0) {
      bytes = file.read(m.data, m.unpacked);
    } else {
      if (!reader) reader = std::make_unique<caffe2::serialize::PyTorchStreamReader>(path);
      auto [data, size] = reader->getRecord(m.name.substr(archive.prefix.size()));
      bytes.assign(static_cast<const char*>(data.get()), size);
    }
    if (code) {
      try {
        check_code(bytes);
      } catch (const Refusal& e) {
        refuse("its TorchScript source '" + m.name.substr(0, 80) + "' " + e.what());
      }
      continue;
    }
    // libtorch looks up the storages of PREFIX/data.pkl in PREFIX/data/, of
    // PREFIX/constants.pkl in PREFIX/constants/; its debug records have none.
    std::string storages;
    if (pickle && m.name.find('/', archive.prefix.size()) == std::string::npos)
      storages = m.name.substr(0, m.name.size() - 4) + "/";
    try {
      PickleWalk(bytes, archive, storages).run();
    } catch (const Refusal& e) {
      refuse("its pickle '" + m.name.substr(0, 80) + "' " + e.what());
    }
  }
}

}  // namespace

std::string torch_archive_problem(const std::string& path) {
  try {
    File file(path);
    const Archive archive = read_directory(file);
    check_version(file, archive);
    check_pickles(file, archive, path);
  } catch (const Refusal& e) {
    return e.what();
  } catch (const c10::Error& e) {  // libtorch inflating a member
    const std::string what = e.what_without_backtrace();
    return "it cannot be read: " + what.substr(0, what.find('\n'));
  }
  return {};
}

void check_torch_archive(const std::string& path) {
  const std::string problem = torch_archive_problem(path);
  if (!problem.empty())
    throw std::invalid_argument("'" + path + "' is neither a swarm checkpoint nor a TorchScript module (" + problem +
                                ")");
}

}  // namespace swarm::policies::learn
