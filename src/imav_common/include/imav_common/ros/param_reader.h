// ParamReader: the one way a nodelet reads its private parameters (~name), after cartographer's
// parameter dictionary.
//
// - Typed: bool, int, double (an integer is a double too), std::string, std::vector of those, and
//   std::map<std::string, double>. A value of another type is an error naming the parameter, never
//   a silent default; so is an absent Require()d one.
// - Logged: Finish() logs every value as resolved, saying whether it was set or is the default.
// - Checked: Finish() warns about the private parameters that nobody read (a typo, a key the code
//   no longer knows), naming each.
// A module reads with one reader per Setup or Configure and fails with error() when it is not empty.
#pragma once

#include <ros/node_handle.h>

#include <map>
#include <set>
#include <string>
#include <vector>

namespace imav {

class ParamReader {
 public:
  // `read_elsewhere`: private parameters that other code reads (the Module base's, those of an
  // earlier reader of the same nodelet), which are therefore not unknown.
  explicit ParamReader(const ros::NodeHandle& pnh, const std::vector<std::string>& read_elsewhere = {});

  // *value holds the default on entry; it is replaced when ~name is set with the right type.
  // False when ~name has a wrong type (error() says so; *value keeps the default).
  template <typename T>
  bool Get(const std::string& name, T* value);
  // The same, but an absent ~name is an error too.
  template <typename T>
  bool Require(const std::string& name, T* value);
  bool Has(const std::string& name) const;

  // Empty, or every problem so far, each naming its parameter ("~name: ...; ").
  const std::string& error() const { return error_; }
  // "name = value (set)" or "name = value (default)", in the order read.
  const std::vector<std::string>& resolved() const { return resolved_; }
  // The private parameters on the server that neither this reader nor read_elsewhere read.
  std::vector<std::string> Unread() const;
  // The names this reader and read_elsewhere cover, for a later reader of the same nodelet.
  std::vector<std::string> Read() const { return {read_.begin(), read_.end()}; }

  // resolved(), joined into one line.
  std::string Summary() const;
  // Logs the resolved values (info) and the unread parameters (warning) under `who`; returns
  // error().
  std::string Finish(const std::string& who) const;

 private:
  bool Lookup(const std::string& name, XmlRpc::XmlRpcValue* v);
  void Resolved(const std::string& name, const std::string& shown, bool set);
  void WrongType(const std::string& name, const char* expected, const XmlRpc::XmlRpcValue& v);

  ros::NodeHandle pnh_;
  std::set<std::string> read_;
  std::vector<std::string> resolved_;
  std::string error_;
};

}  // namespace imav
