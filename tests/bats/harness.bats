#!/usr/bin/env bats
# The test harness itself (tests/run-all.sh): a failing unit test, a failing
# pytest test, a failing Bats test, a silent runner or a crash must fail
# `make test`; skips are
# counted apart from passes. Each case builds a small tree of its own with a
# copy of the harness, so the harness runs there and not on this suite.
load common
bats_require_minimum_version 1.5.0

# A tree with the harness, a GoogleTest binary built from the given body,
# a pytest folder with one test module ($PYTEST_BODY, by default one passing
# test) and a Bats folder with the given test bodies.
make_tree() {
  local gtest_body=$1; shift
  rm -rf tree
  mkdir -p tree/tests/bats tree/tests/python tree/build
  cp "$ROOT/tests/run-all.sh" tree/tests/
  printf '%s\n' "${PYTEST_BODY:-def test_passes(): pass}" > tree/tests/python/test_t.py
  printf '#include <gtest/gtest.h>\n%s\n' "$gtest_body" > tree/t.cpp
  g++ -std=c++17 tree/t.cpp -lgtest -lgtest_main -pthread -o tree/build/unit_tests
  local i=0
  for body in "$@"; do
    i=$((i + 1))
    printf '#!/usr/bin/env bats\n%s\n' "$body" > "tree/tests/bats/t$i.bats"
  done
}

@test "harness: all passing runners pass and are counted" {
  make_tree 'TEST(A, Passes) { EXPECT_EQ(1, 1); } TEST(A, AlsoPasses) { SUCCEED(); }' \
            '@test "passes" { true; }'
  run tree/tests/run-all.sh
  assert_success
  assert_line "4 passed, 0 failed, 0 skipped"
}

@test "harness: a failing unit test fails the harness" {
  make_tree 'TEST(A, Passes) { SUCCEED(); } TEST(A, Fails) { EXPECT_EQ(1, 2); }' \
            '@test "passes" { true; }'
  run tree/tests/run-all.sh
  assert_failure
  assert_line "3 passed, 1 failed, 0 skipped"
}

@test "harness: a failing Bats test fails the harness" {
  make_tree 'TEST(A, Passes) { SUCCEED(); }' \
            '@test "passes" { true; }' '@test "fails" { false; }'
  run tree/tests/run-all.sh
  assert_failure
  assert_line "3 passed, 1 failed, 0 skipped"
}

@test "harness: skips are counted apart, in both runners" {
  make_tree 'TEST(A, Passes) { SUCCEED(); } TEST(A, Skips) { GTEST_SKIP() << "no reason"; }' \
            '@test "passes" { true; }' '@test "skips" { skip "no reason"; }'
  run tree/tests/run-all.sh
  assert_success
  assert_line "3 passed, 0 failed, 2 skipped"
}

@test "harness: a unit binary that crashes or reports nothing fails the harness" {
  make_tree 'TEST(A, Passes) { SUCCEED(); }' '@test "passes" { true; }'
  printf '#!/bin/sh\nexit 0\n' > tree/build/unit_tests
  run tree/tests/run-all.sh
  assert_failure
  assert_output --partial "wrote no XML report"
  make_tree 'TEST(A, Aborts) { std::abort(); }' '@test "passes" { true; }'
  run tree/tests/run-all.sh
  assert_failure
}

@test "harness: a missing unit binary or an empty Bats folder fails the harness" {
  make_tree 'TEST(A, Passes) { SUCCEED(); }' '@test "passes" { true; }'
  rm tree/build/unit_tests
  run tree/tests/run-all.sh
  assert_failure
  assert_output --partial "is missing"
  make_tree 'TEST(A, Passes) { SUCCEED(); }'
  rm -f tree/tests/bats/*.bats
  run tree/tests/run-all.sh
  assert_failure
}

@test "harness: a failing or erring pytest test fails the harness, a skip is counted apart" {
  PYTEST_BODY=$'def test_passes(): pass\ndef test_fails(): assert 1 == 2\ndef test_skips():\n    import pytest; pytest.skip("no reason")' \
    make_tree 'TEST(A, Passes) { SUCCEED(); }' '@test "passes" { true; }'
  run tree/tests/run-all.sh
  assert_failure
  assert_line "3 passed, 1 failed, 1 skipped"
  PYTEST_BODY='import no_such_module_anywhere' make_tree 'TEST(A, Passes) { SUCCEED(); }' '@test "passes" { true; }'
  run tree/tests/run-all.sh
  assert_failure
}

@test "harness: a missing pytest folder or one without tests fails the harness" {
  make_tree 'TEST(A, Passes) { SUCCEED(); }' '@test "passes" { true; }'
  rm -r tree/tests/python
  run tree/tests/run-all.sh
  assert_failure
  assert_output --partial "tests/python is missing"
  PYTEST_BODY='x = 1' make_tree 'TEST(A, Passes) { SUCCEED(); }' '@test "passes" { true; }'
  run tree/tests/run-all.sh
  assert_failure
  assert_output --partial "ran no test"
}
