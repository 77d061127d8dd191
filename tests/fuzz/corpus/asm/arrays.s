; .array: the bounds check's debug information, on the access after it.
        .pdata
buf:    .space 16
        .data
tab:    .space 12
        .text
main:   pid p0, iproc
        pand.u32 p0, p0, 12
        .array "buf", [buf], 4, 4
        pstx.i32 p0, [p0 + buf]
        .array "loc", [s3 + 8], 2, 3
        pldx.i16 p1, [p0 + s3 + 8]
        .array "tab", [tab + 4], 4, 2
        sld.i32 s4, [s5 + tab]
        .array "far", [16], 8, 1
        rfetch.i64 p2, p0, [p0 + 16]
        halt
