#pragma once
// A component's settings, type-erased: any struct S with describe(S&, ConfigVisitor&), copied by
// value with the config that holds it. The registry creates each at its defaults; the component
// that owns it reads it back with get<S>().
#include <memory>
#include <stdexcept>
#include <typeinfo>
#include <utility>

#include "config/visitor.hpp"

namespace pgbench {

namespace detail {
// describe(S&, ConfigVisitor&), found by argument-dependent lookup where S is declared
template <class S>
void describe_section(S& s, ConfigVisitor& v) {
  describe(s, v);
}
}  // namespace detail

class Section {
 public:
  Section() = default;
  template <class S>
  static Section of(S value = S{}) {
    Section s;
    s.p_ = std::make_unique<Model<S>>(std::move(value));
    return s;
  }
  Section(const Section& o) : p_(o.p_ ? o.p_->clone() : nullptr) {}
  Section& operator=(const Section& o) {
    if (this != &o) p_ = o.p_ ? o.p_->clone() : nullptr;
    return *this;
  }
  Section(Section&&) noexcept = default;
  Section& operator=(Section&&) noexcept = default;
  ~Section() = default;

  bool empty() const { return !p_; }
  void describe(ConfigVisitor& v) {
    if (p_) p_->describe(v);
  }
  template <class S>
  bool holds() const {
    return p_ && typeid(*p_) == typeid(Model<S>);
  }
  // The settings as S; asking for another type is a bug (std::logic_error, exit code 70).
  template <class S>
  S& get() {
    if (!holds<S>()) throw std::logic_error(std::string("config section is not a ") + typeid(S).name());
    return static_cast<Model<S>&>(*p_).value;
  }
  template <class S>
  const S& get() const {
    return const_cast<Section*>(this)->get<S>();
  }

 private:
  struct Base {
    virtual ~Base() = default;
    virtual void describe(ConfigVisitor& v) = 0;
    virtual std::unique_ptr<Base> clone() const = 0;
  };
  template <class S>
  struct Model final : Base {
    explicit Model(S v) : value(std::move(v)) {}
    void describe(ConfigVisitor& v) override { detail::describe_section(value, v); }
    std::unique_ptr<Base> clone() const override { return std::make_unique<Model>(value); }
    S value;
  };
  std::unique_ptr<Base> p_;
};

}  // namespace pgbench
