#include "imav_common/ros/param_reader.h"

#include <ros/console.h>
#include <ros/param.h>

#include <iomanip>
#include <sstream>

namespace imav {
namespace {

const char* TypeName(const XmlRpc::XmlRpcValue& v) {
  switch (v.getType()) {
    case XmlRpc::XmlRpcValue::TypeBoolean: return "a boolean";
    case XmlRpc::XmlRpcValue::TypeInt: return "an integer";
    case XmlRpc::XmlRpcValue::TypeDouble: return "a double";
    case XmlRpc::XmlRpcValue::TypeString: return "a string";
    case XmlRpc::XmlRpcValue::TypeArray: return "a list";
    case XmlRpc::XmlRpcValue::TypeStruct: return "a dictionary";
    default: return "of another type";
  }
}

// XmlRpc's accessors are not const: every conversion takes a copy.
bool From(XmlRpc::XmlRpcValue v, bool* out) {
  if (v.getType() != XmlRpc::XmlRpcValue::TypeBoolean) return false;
  *out = static_cast<bool>(v);
  return true;
}
bool From(XmlRpc::XmlRpcValue v, int* out) {
  if (v.getType() != XmlRpc::XmlRpcValue::TypeInt) return false;
  *out = static_cast<int>(v);
  return true;
}
bool From(XmlRpc::XmlRpcValue v, double* out) {
  if (v.getType() == XmlRpc::XmlRpcValue::TypeInt) {
    *out = static_cast<int>(v);
    return true;
  }
  if (v.getType() != XmlRpc::XmlRpcValue::TypeDouble) return false;
  *out = static_cast<double>(v);
  return true;
}
bool From(XmlRpc::XmlRpcValue v, std::string* out) {
  if (v.getType() != XmlRpc::XmlRpcValue::TypeString) return false;
  *out = static_cast<std::string>(v);
  return true;
}
template <typename T>
bool From(XmlRpc::XmlRpcValue v, std::vector<T>* out) {
  if (v.getType() != XmlRpc::XmlRpcValue::TypeArray) return false;
  std::vector<T> list(v.size());
  for (int i = 0; i < v.size(); ++i) {
    T item{};
    if (!From(v[i], &item)) return false;
    list[i] = item;
  }
  *out = std::move(list);
  return true;
}
bool From(XmlRpc::XmlRpcValue v, std::map<std::string, double>* out) {
  if (v.getType() != XmlRpc::XmlRpcValue::TypeStruct) return false;
  std::map<std::string, double> map;
  for (auto& [key, item] : v) {
    if (!From(item, &map[key])) return false;
  }
  *out = std::move(map);
  return true;
}

template <typename T>
const char* Expected();
template <> const char* Expected<bool>() { return "a boolean"; }
template <> const char* Expected<int>() { return "an integer"; }
template <> const char* Expected<double>() { return "a number"; }
template <> const char* Expected<std::string>() { return "a string"; }
template <> const char* Expected<std::vector<bool>>() { return "a list of booleans"; }
template <> const char* Expected<std::vector<int>>() { return "a list of integers"; }
template <> const char* Expected<std::vector<double>>() { return "a list of numbers"; }
template <> const char* Expected<std::vector<std::string>>() { return "a list of strings"; }
template <> const char* Expected<std::map<std::string, double>>() { return "a dictionary of numbers"; }

void Show(std::ostream& s, bool v) { s << (v ? "true" : "false"); }
void Show(std::ostream& s, int v) { s << v; }
void Show(std::ostream& s, double v) { s << std::setprecision(12) << v; }
void Show(std::ostream& s, const std::string& v) { s << '"' << v << '"'; }
template <typename T>
void Show(std::ostream& s, const std::vector<T>& v) {
  s << '[';
  for (size_t i = 0; i < v.size(); ++i) {
    if (i) s << ", ";
    Show(s, static_cast<T>(v[i]));
  }
  s << ']';
}
void Show(std::ostream& s, const std::map<std::string, double>& v) {
  s << '{';
  for (auto it = v.begin(); it != v.end(); ++it) {
    if (it != v.begin()) s << ", ";
    s << it->first << ": ";
    Show(s, it->second);
  }
  s << '}';
}

}  // namespace

ParamReader::ParamReader(const ros::NodeHandle& pnh, const std::vector<std::string>& read_elsewhere)
    : pnh_(pnh), read_(read_elsewhere.begin(), read_elsewhere.end()) {}

bool ParamReader::Has(const std::string& name) const { return pnh_.hasParam(name); }

bool ParamReader::Lookup(const std::string& name, XmlRpc::XmlRpcValue* v) {
  read_.insert(name);
  return pnh_.getParam(name, *v);
}

void ParamReader::Resolved(const std::string& name, const std::string& shown, bool set) {
  resolved_.push_back(name + " = " + shown + (set ? " (set)" : " (default)"));
}

void ParamReader::WrongType(const std::string& name, const char* expected, const XmlRpc::XmlRpcValue& v) {
  error_ += "~" + name + " must be " + expected + ", not " + TypeName(v) + "; ";
}

template <typename T>
bool ParamReader::Get(const std::string& name, T* value) {
  XmlRpc::XmlRpcValue v;
  const bool set = Lookup(name, &v);
  if (set && !From(v, value)) {
    WrongType(name, Expected<T>(), v);
    return false;
  }
  std::ostringstream shown;
  Show(shown, *value);
  Resolved(name, shown.str(), set);
  return true;
}

template <typename T>
bool ParamReader::Require(const std::string& name, T* value) {
  if (!Has(name)) {
    read_.insert(name);
    error_ += "~" + name + " is not set; ";
    return false;
  }
  return Get(name, value);
}

std::vector<std::string> ParamReader::Unread() const {
  std::vector<std::string> all, unread;
  if (!ros::param::getParamNames(all)) return unread;
  const std::string prefix = pnh_.getNamespace() + "/";
  std::set<std::string> seen;
  for (const std::string& full : all) {
    if (full.compare(0, prefix.size(), prefix) != 0) continue;
    const std::string key = full.substr(prefix.size(), full.find('/', prefix.size()) - prefix.size());
    if (!read_.count(key) && seen.insert(key).second) unread.push_back(key);
  }
  return unread;
}

std::string ParamReader::Summary() const {
  std::string line;
  for (const std::string& r : resolved_) line += (line.empty() ? "" : ", ") + r;
  return line.empty() ? "none" : line;
}

std::string ParamReader::Finish(const std::string& who) const {
  ROS_INFO("%s parameters: %s", who.c_str(), Summary().c_str());
  for (const std::string& key : Unread()) {
    ROS_WARN("%s: private parameter ~%s is set but nothing reads it (a typo?)", who.c_str(), key.c_str());
  }
  return error_;
}

#define IMAV_PARAM_TYPE(T)                                        \
  template bool ParamReader::Get<T>(const std::string&, T*);     \
  template bool ParamReader::Require<T>(const std::string&, T*);
IMAV_PARAM_TYPE(bool)
IMAV_PARAM_TYPE(int)
IMAV_PARAM_TYPE(double)
IMAV_PARAM_TYPE(std::string)
IMAV_PARAM_TYPE(std::vector<bool>)
IMAV_PARAM_TYPE(std::vector<int>)
IMAV_PARAM_TYPE(std::vector<double>)
IMAV_PARAM_TYPE(std::vector<std::string>)
using StringToDouble = std::map<std::string, double>;
IMAV_PARAM_TYPE(StringToDouble)
#undef IMAV_PARAM_TYPE

}  // namespace imav
