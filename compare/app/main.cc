// placeholder: the mesowall program (compare/ owns it)
#include <iostream>
int main() { std::cerr << "mesowall: not built yet\n"; return 1; }
