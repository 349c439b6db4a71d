// Mutable static state the lint must find (tests/lint/run_lint.sh).
int Count() {
  static std::mutex mutex;
  static const int kFine = 1;
  static std::atomic<int> counter{0};
  return ++counter;
}
int g_calls = 0;
const int kAlsoFine = 1;
static int Helper(int x);
