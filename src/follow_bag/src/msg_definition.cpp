#include "follow_bag/msg_definition.hpp"

#include <cctype>
#include <functional>
#include <set>
#include <stdexcept>

namespace follow::bag {
namespace {

struct Token {
  std::string text;
  int line = 0;
};

// Comments and preprocessor lines out, the rest into identifiers (with ::), numbers,
// string literals and single punctuation characters.
std::vector<Token> tokenize(const std::string& file, const std::string& src) {
  std::vector<Token> out;
  int line = 1;
  std::size_t i = 0;
  bool line_start = true;
  auto fail = [&](const std::string& what) {
    throw std::runtime_error(file + ":" + std::to_string(line) + ": " + what);
  };
  while (i < src.size()) {
    const char c = src[i];
    if (c == '\n') {
      ++line;
      ++i;
      line_start = true;
      continue;
    }
    if (std::isspace(static_cast<unsigned char>(c))) {
      ++i;
      continue;
    }
    if (line_start && c == '#') {  // #include, #ifndef, #define, #endif
      while (i < src.size() && src[i] != '\n') ++i;
      continue;
    }
    line_start = false;
    if (src.compare(i, 2, "//") == 0) {
      while (i < src.size() && src[i] != '\n') ++i;
      continue;
    }
    if (src.compare(i, 2, "/*") == 0) {
      const std::size_t end = src.find("*/", i + 2);
      if (end == std::string::npos) fail("unterminated comment");
      for (std::size_t k = i; k < end; ++k) line += src[k] == '\n';
      i = end + 2;
      continue;
    }
    if (std::isalpha(static_cast<unsigned char>(c)) || c == '_') {
      std::size_t j = i;
      while (j < src.size() &&
             (std::isalnum(static_cast<unsigned char>(src[j])) || src[j] == '_' || src.compare(j, 2, "::") == 0))
        j += src.compare(j, 2, "::") == 0 ? 2 : 1;
      out.push_back({src.substr(i, j - i), line});
      i = j;
      continue;
    }
    if (std::isdigit(static_cast<unsigned char>(c)) || c == '-' || c == '.') {
      std::size_t j = i + 1;
      while (j < src.size() && (std::isalnum(static_cast<unsigned char>(src[j])) || src[j] == '.' ||
                                ((src[j] == '-' || src[j] == '+') && (src[j - 1] == 'e' || src[j - 1] == 'E'))))
        ++j;
      out.push_back({src.substr(i, j - i), line});
      i = j;
      continue;
    }
    if (c == '"') {
      std::size_t j = i + 1;
      while (j < src.size() && src[j] != '"') j += src[j] == '\\' ? 2 : 1;
      if (j >= src.size()) fail("unterminated string");
      out.push_back({src.substr(i, j + 1 - i), line});
      i = j + 1;
      continue;
    }
    if (std::string("{}<>[];=,@()").find(c) != std::string::npos) {
      out.push_back({std::string(1, c), line});
      ++i;
      continue;
    }
    fail(std::string("unexpected character '") + c + "'");
  }
  return out;
}

// IDL primitive type -> .msg primitive type.
const std::map<std::string, std::string>& primitives() {
  static const std::map<std::string, std::string> m = {
      {"boolean", "bool"},    {"octet", "byte"},      {"char", "char"},       {"int8", "int8"},
      {"uint8", "uint8"},     {"int16", "int16"},     {"uint16", "uint16"},   {"int32", "int32"},
      {"uint32", "uint32"},   {"int64", "int64"},     {"uint64", "uint64"},   {"float", "float32"},
      {"double", "float64"},  {"string", "string"},   {"wstring", "wstring"},
  };
  return m;
}

struct Typedef {
  std::string element;  // IDL type
  std::string dims;     // "[36]"
};

class Parser {
 public:
  Parser(std::string file, std::vector<Token> tokens, std::map<std::string, MsgType>& types,
         std::map<std::string, Typedef>& typedefs)
      : file_(std::move(file)), t_(std::move(tokens)), types_(types), typedefs_(typedefs) {}

  void parse() {
    while (pos_ < t_.size()) definition();
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    const int line = pos_ < t_.size() ? t_[pos_].line : (t_.empty() ? 1 : t_.back().line);
    throw std::runtime_error(file_ + ":" + std::to_string(line) + ": " + what);
  }
  const std::string& peek() const {
    static const std::string end;
    return pos_ < t_.size() ? t_[pos_].text : end;
  }
  std::string next() {
    if (pos_ >= t_.size()) fail("unexpected end of file");
    return t_[pos_++].text;
  }
  void expect(const std::string& s) {
    const std::string got = next();
    if (got != s) {
      --pos_;
      fail("expected '" + s + "', found '" + got + "'");
    }
  }
  std::string scoped(const std::string& name) const {
    std::string s;
    for (const auto& m : modules_) s += m + "::";
    return s + name;
  }
  void annotation() {  // @verbatim(...), @default(...), @key...: read past
    expect("@");
    next();
    if (peek() == "(") {
      int depth = 0;
      do {
        const std::string s = next();
        depth += s == "(" ? 1 : s == ")" ? -1 : 0;
      } while (depth > 0);
    }
  }

  void definition() {
    if (peek() == "@") return annotation();
    const std::string kw = next();
    if (kw == "module") {
      const std::string name = next();
      expect("{");
      modules_.push_back(name);
      while (peek() != "}") definition();
      expect("}");
      expect(";");
      modules_.pop_back();
    } else if (kw == "struct") {
      structure();
    } else if (kw == "typedef") {
      const std::string element = type_spec();
      const std::string name = next();
      const std::string dims = array_dims();
      expect(";");
      typedefs_[scoped(name)] = {element, dims};
    } else if (kw == "const") {
      constant();
    } else {
      --pos_;
      fail("'" + kw + "' is not in the IDL subset read here (module, struct, typedef, const)");
    }
  }

  // "[36]" for `name[36]`, "" for a plain name.
  std::string array_dims() {
    std::string dims;
    while (peek() == "[") {
      next();
      dims += "[" + next() + "]";
      expect("]");
    }
    return dims;
  }

  // The scopes a name can be meant in, innermost first: "a::msg::", "a::", "".
  std::vector<std::string> scopes() const {
    std::vector<std::string> out;
    for (std::size_t n = modules_.size() + 1; n-- > 0;) {
      std::string s;
      for (std::size_t k = 0; k < n; ++k) s += modules_[k] + "::";
      out.push_back(s);
    }
    return out;
  }

  // A type as written: a primitive, a scoped name, string<N>, sequence<T[, N]>.
  std::string type_spec() {
    std::string base = next();
    if ((base == "sequence" || base == "string" || base == "wstring") && peek() == "<") {
      next();
      std::string inner = base == "sequence" ? type_spec() : next();
      std::string bound;
      if (base == "sequence" && peek() == ",") {
        next();
        bound = next();
      }
      expect(">");
      return base + "<" + inner + (bound.empty() ? "" : "," + bound) + ">";
    }
    if (base == "unsigned" || base == "long") fail("write integer types as int32, uint64, ... (found '" + base + "')");
    return base;
  }

  // The ROS name of a scoped IDL struct name, resolved against the current modules.
  std::string resolve_struct(const std::string& name) const {
    for (const auto& scope : scopes()) {
      const std::string c = scope + name;
      const std::size_t a = c.find("::"), b = c.rfind("::");
      if (a == std::string::npos || a == b) continue;
      const std::string ros = c.substr(0, a) + "/" + c.substr(a + 2, b - a - 2) + "/" + c.substr(b + 2);
      if (types_.count(ros)) return ros;
    }
    return {};
  }

  // IDL type -> (.msg element type, nested ROS name or "").
  std::pair<std::string, std::string> msg_element(const std::string& idl) {
    if (auto it = primitives().find(idl); it != primitives().end()) return {it->second, {}};
    if (idl.rfind("string<", 0) == 0) return {"string<=" + idl.substr(7, idl.size() - 8), {}};
    if (idl.rfind("wstring<", 0) == 0) return {"wstring<=" + idl.substr(8, idl.size() - 9), {}};
    const std::string ros = resolve_struct(idl);
    if (ros.empty()) fail("unknown type '" + idl + "' (its IDL must come first)");
    const std::size_t a = ros.find('/'), b = ros.rfind('/');
    return {ros.substr(0, a) + "/" + ros.substr(b + 1), ros};
  }

  MsgField field(std::string idl, const std::string& name, std::string dims) {
    // A typedef of an array: its element with its dimensions.
    for (const auto& scope : scopes()) {
      if (auto it = typedefs_.find(scope + idl); it != typedefs_.end()) {
        idl = it->second.element;
        dims = it->second.dims + dims;
        break;
      }
    }
    MsgField f;
    f.name = name;
    std::string suffix;
    if (idl.rfind("sequence<", 0) == 0) {
      std::string inner = idl.substr(9, idl.size() - 10);
      std::string bound;
      // the bound follows the last comma outside any nested <>
      int depth = 0;
      for (std::size_t k = inner.size(); k-- > 0;) {
        depth += inner[k] == '>' ? 1 : inner[k] == '<' ? -1 : 0;
        if (inner[k] == ',' && depth == 0) {
          bound = inner.substr(k + 1);
          inner = inner.substr(0, k);
          break;
        }
      }
      idl = inner;
      suffix = bound.empty() ? "[]" : "[<=" + bound + "]";
    }
    if (!dims.empty() && !suffix.empty()) fail("field '" + name + "': an array of sequences has no .msg form");
    const auto [element, nested] = msg_element(idl);
    f.type = element + (dims.empty() ? suffix : dims);
    f.base = nested.empty() ? element : nested;
    f.nested = !nested.empty();
    return f;
  }

  void structure() {
    const std::string name = next();
    if (modules_.size() != 2 || modules_[1] != "msg")
      fail("struct '" + name + "' is not in a <package>::msg module");
    MsgType type;
    type.ros_name = modules_[0] + "/msg/" + name;
    expect("{");
    while (peek() != "}") {
      if (peek() == "@") {
        annotation();
        continue;
      }
      const std::string idl = type_spec();
      const std::string member = next();
      const std::string dims = array_dims();
      type.fields.push_back(field(idl, member, dims));  // before the ';': errors name this line
      expect(";");
    }
    expect("}");
    expect(";");
    // constants declared before the struct, in <Name>_Constants
    if (auto it = pending_constants_.find(scoped(name)); it != pending_constants_.end()) {
      type.constants = it->second;
      pending_constants_.erase(it);
    }
    types_[type.ros_name] = std::move(type);
  }

  void constant() {
    if (modules_.size() != 3 || modules_[1] != "msg" || modules_[2].size() <= 10 ||
        modules_[2].compare(modules_[2].size() - 10, 10, "_Constants") != 0)
      fail("a const outside a <package>::msg::<Name>_Constants module");
    const std::string idl = type_spec();
    const std::string name = next();
    expect("=");
    std::string value = next();
    expect(";");
    auto it = primitives().find(idl);
    std::string type = it != primitives().end() ? it->second : idl;
    if (idl.rfind("string<", 0) == 0) type = "string<=" + idl.substr(7, idl.size() - 8);
    if (type == "bool") value = value == "TRUE" ? "true" : value == "FALSE" ? "false" : value;
    const std::string owner = modules_[0] + "::msg::" + modules_[2].substr(0, modules_[2].size() - 10);
    pending_constants_[owner].push_back(type + " " + name + "=" + value);
  }

  std::string file_;
  std::vector<Token> t_;
  std::size_t pos_ = 0;
  std::vector<std::string> modules_;
  std::map<std::string, MsgType>& types_;
  std::map<std::string, Typedef>& typedefs_;
  std::map<std::string, std::vector<std::string>> pending_constants_;
};

}  // namespace

MessageDefinitions::MessageDefinitions(const std::map<std::string, std::string>& files) {
  // A file may use types of files after it in the map's order: parse in rounds, each file
  // once all it needs is known (as #include would have it).
  std::map<std::string, Typedef> typedefs;
  std::map<std::string, std::string> left = files;
  while (!left.empty()) {
    std::string first_error;
    bool progress = false;
    for (auto it = left.begin(); it != left.end();) {
      try {
        auto types = types_;
        auto defs = typedefs;
        Parser(it->first, tokenize(it->first, it->second), types, defs).parse();
        types_ = std::move(types);
        typedefs = std::move(defs);
        it = left.erase(it);
        progress = true;
      } catch (const std::runtime_error& e) {
        if (first_error.empty()) first_error = e.what();
        ++it;
      }
    }
    if (!progress) throw std::runtime_error(first_error);
  }
}

const MsgType& MessageDefinitions::type(const std::string& ros_name) const {
  const auto it = types_.find(ros_name);
  if (it == types_.end()) throw std::out_of_range("no message definition of type '" + ros_name + "'");
  return it->second;
}

std::string MessageDefinitions::msg_text(const std::string& ros_name) const {
  const MsgType& t = type(ros_name);
  std::string out;
  for (const auto& c : t.constants) out += c + "\n";
  for (const auto& f : t.fields) out += f.type + " " + f.name + "\n";
  return out;
}

std::string MessageDefinitions::schema(const std::string& ros_name) const {
  std::string out = msg_text(ros_name);
  std::vector<std::string> order;
  std::set<std::string> seen{ros_name};
  std::function<void(const std::string&)> visit = [&](const std::string& name) {
    for (const auto& f : type(name).fields)
      if (f.nested && seen.insert(f.base).second) {
        order.push_back(f.base);
        visit(f.base);
      }
  };
  visit(ros_name);
  for (const auto& dep : order) {
    const std::size_t a = dep.find('/'), b = dep.rfind('/');
    out += std::string(80, '=') + "\nMSG: " + dep.substr(0, a) + "/" + dep.substr(b + 1) + "\n" + msg_text(dep);
  }
  return out;
}

bool MessageDefinitions::starts_with_stamp(const std::string& ros_name) const {
  const MsgType& t = type(ros_name);
  if (ros_name == "builtin_interfaces/msg/Time") return true;
  if (t.fields.empty() || !t.fields.front().nested) return false;
  const std::string& first = t.fields.front().base;
  return (first == "std_msgs/msg/Header" || first == "builtin_interfaces/msg/Time") &&
         t.fields.front().type.find('[') == std::string::npos;
}

}  // namespace follow::bag
