#include <mpl.h>
#include <pmath.h>
#define SQ(x) ((x) * (x))
#define CAT(a, b) a ## b
#define STR(a) #a
#if defined(_MPL) && __STDMPL__ >= 1
plural float CAT(val, ue);
#elif 0
#error never
#else
int value;
#endif
#undef SQ
#define SQ(x) (x)
void main() { value = p_sin(SQ((float)iproc)) + __LINE__; phase(STR(done)); }
