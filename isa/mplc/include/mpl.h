/* mpl.h: the header MasPar MPL programs include first. In mplc the language's built-ins are
 * part of the language itself, so this header declares nothing that would clash with them: it
 * names them for the reader and gives the macros period code tests.
 *
 * Built in (no declaration needed): the storage classes plural, singular and visible; the PE
 * identities iproc, ixproc, iyproc (plural) and nproc, nxproc, nyproc (singular); the X-net
 * (xnetN[d].x ... xnetNW[d].x, xnetc..., xnetp...), the router (router[pe].x), proc[pe].x; the
 * reductions and scans (reduceAdd ...; scanAdd ...); globalor; sqrt, floor, ceil, round, fabs,
 * abs, min, max, sin, cos; printf; dpuTimerStart, dpuTimerElapsed; phase.
 *
 * Predefined by mplc: _MPL and __STDMPL__ (as MasPar's compiler), and __MPSIM__.
 */
#ifndef MPL_H
#define MPL_H

/* The machine's PE grid is known only at run time (nxproc, nyproc); code written for a fixed
 * array size tests these. */
#define MPL_MAX_NXPROC 256
#define MPL_MAX_NYPROC 256

#endif /* MPL_H */
