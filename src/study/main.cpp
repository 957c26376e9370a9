// dpb-study: run user studies with dpb (docs/study.md).
int main() { return 0; }
