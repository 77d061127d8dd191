#include "no_such_header.h"
#if
#endif
#define F(a, a) a
#ifdef
#error stop
#line 99 "elsewhere.m"
void main() { undeclared = 1; }
/* never closed
