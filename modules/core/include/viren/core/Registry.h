#pragma once
/// \file Registry.h
/// A typed registry: modules register what they offer in initialize(); the app and the CLI look
/// it up. No global object pool: each registry is owned by the ModuleContext.

#include <memory>
#include <string>
#include <vector>

namespace viren {

template <typename T>
class Registry {
 public:
  struct Entry {
    std::string owner;  ///< name of the module that registered it
    std::unique_ptr<T> object;
  };

  /// Registers an object on behalf of module `owner`; returns a pointer that stays valid.
  T* add(const std::string& owner, std::unique_ptr<T> object) {
    entries_.push_back({owner, std::move(object)});
    return entries_.back().object.get();
  }
  /// Removes every object a module registered (on unload).
  void removeOwnedBy(const std::string& owner) {
    std::erase_if(entries_, [&](const Entry& e) { return e.owner == owner; });
  }
  std::vector<T*> all() const {
    std::vector<T*> out;
    for (const auto& e : entries_) out.push_back(e.object.get());
    return out;
  }
  const std::vector<Entry>& entries() const { return entries_; }
  std::size_t size() const { return entries_.size(); }

 private:
  std::vector<Entry> entries_;
};

}  // namespace viren
