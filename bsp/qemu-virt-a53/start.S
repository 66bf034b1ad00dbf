// Entry and exception vectors of the bare-metal Cortex-A53 image (QEMU `virt`).
//
// QEMU starts the ELF at _start on core 0 at EL1 (no EL2/EL3 without virtualization=on or
// secure=on), MMU and caches off. Start-up: the stack, the FPU and Advanced SIMD on before any
// C++ (the compiler uses the SIMD registers for plain copies), the vector base, then
// start_run_time() in startup.cpp.
//
// The IRQ entry saves every register the interrupted code may hold live: x0-x30, the 32 SIMD
// and FP registers, FPCR/FPSR and ELR/SPSR. The control tick runs in this interrupt and uses
// the FPU (double), so a partial save (only the caller-saved half, as a C ABI call would
// assume) is not enough: the interrupted main loop may hold values in v8-v15 too.
    .section .text.boot, "ax"
    .global _start
_start:
    mrs     x0, CurrentEL
    cmp     x0, #(1 << 2)            // EL1
    b.ne    wrong_exception_level
    ldr     x0, =__stack_top__
    mov     sp, x0
    mov     x0, #(3 << 20)           // CPACR_EL1.FPEN = 0b11: FP/SIMD not trapped at EL0/EL1
    msr     cpacr_el1, x0
    isb
    ldr     x0, =exception_vectors
    msr     vbar_el1, x0
    isb
    bl      start_run_time           // does not return
wrong_exception_level:
    wfe
    b       wrong_exception_level

// One vector entry: 128 bytes, branching to its handler.
.macro vector_entry handler
    .balign 0x80
    b       \handler
.endm

    .section .text.vectors, "ax"
    .balign 0x800
exception_vectors:
    // current EL with SP_EL0 (not used: the image runs on SP_EL1)
    vector_entry unexpected_exception_entry
    vector_entry unexpected_exception_entry
    vector_entry unexpected_exception_entry
    vector_entry unexpected_exception_entry
    // current EL with SP_ELx: where the image's own exceptions arrive
    vector_entry synchronous_exception_entry
    vector_entry irq_entry
    vector_entry unexpected_exception_entry   // FIQ
    vector_entry unexpected_exception_entry   // SError
    // lower EL, AArch64 and AArch32 (there is no lower EL code)
    .rept 8
    vector_entry unexpected_exception_entry
    .endr

// 32 general registers (x0-x30 and one pad), 32 128-bit SIMD registers, FPCR/FPSR, ELR/SPSR.
    .equ FRAME_GENERAL, 0
    .equ FRAME_SIMD, 256
    .equ FRAME_SYSTEM, 256 + 512
    .equ FRAME_SIZE, 256 + 512 + 32

irq_entry:
    sub     sp, sp, #FRAME_SIZE
    stp     x0, x1, [sp, #0]
    stp     x2, x3, [sp, #16]
    stp     x4, x5, [sp, #32]
    stp     x6, x7, [sp, #48]
    stp     x8, x9, [sp, #64]
    stp     x10, x11, [sp, #80]
    stp     x12, x13, [sp, #96]
    stp     x14, x15, [sp, #112]
    stp     x16, x17, [sp, #128]
    stp     x18, x19, [sp, #144]
    stp     x20, x21, [sp, #160]
    stp     x22, x23, [sp, #176]
    stp     x24, x25, [sp, #192]
    stp     x26, x27, [sp, #208]
    stp     x28, x29, [sp, #224]
    str     x30, [sp, #240]
    add     x0, sp, #FRAME_SIMD
    stp     q0, q1, [x0, #0]
    stp     q2, q3, [x0, #32]
    stp     q4, q5, [x0, #64]
    stp     q6, q7, [x0, #96]
    stp     q8, q9, [x0, #128]
    stp     q10, q11, [x0, #160]
    stp     q12, q13, [x0, #192]
    stp     q14, q15, [x0, #224]
    stp     q16, q17, [x0, #256]
    stp     q18, q19, [x0, #288]
    stp     q20, q21, [x0, #320]
    stp     q22, q23, [x0, #352]
    stp     q24, q25, [x0, #384]
    stp     q26, q27, [x0, #416]
    stp     q28, q29, [x0, #448]
    stp     q30, q31, [x0, #480]
    mrs     x1, fpcr
    mrs     x2, fpsr
    mrs     x3, elr_el1
    mrs     x4, spsr_el1
    add     x0, sp, #FRAME_SYSTEM
    stp     x1, x2, [x0, #0]
    stp     x3, x4, [x0, #16]
    bl      irq_handler
    add     x0, sp, #FRAME_SYSTEM
    ldp     x1, x2, [x0, #0]
    ldp     x3, x4, [x0, #16]
    msr     fpcr, x1
    msr     fpsr, x2
    msr     elr_el1, x3
    msr     spsr_el1, x4
    add     x0, sp, #FRAME_SIMD
    ldp     q0, q1, [x0, #0]
    ldp     q2, q3, [x0, #32]
    ldp     q4, q5, [x0, #64]
    ldp     q6, q7, [x0, #96]
    ldp     q8, q9, [x0, #128]
    ldp     q10, q11, [x0, #160]
    ldp     q12, q13, [x0, #192]
    ldp     q14, q15, [x0, #224]
    ldp     q16, q17, [x0, #256]
    ldp     q18, q19, [x0, #288]
    ldp     q20, q21, [x0, #320]
    ldp     q22, q23, [x0, #352]
    ldp     q24, q25, [x0, #384]
    ldp     q26, q27, [x0, #416]
    ldp     q28, q29, [x0, #448]
    ldp     q30, q31, [x0, #480]
    ldp     x0, x1, [sp, #0]
    ldp     x2, x3, [sp, #16]
    ldp     x4, x5, [sp, #32]
    ldp     x6, x7, [sp, #48]
    ldp     x8, x9, [sp, #64]
    ldp     x10, x11, [sp, #80]
    ldp     x12, x13, [sp, #96]
    ldp     x14, x15, [sp, #112]
    ldp     x16, x17, [sp, #128]
    ldp     x18, x19, [sp, #144]
    ldp     x20, x21, [sp, #160]
    ldp     x22, x23, [sp, #176]
    ldp     x24, x25, [sp, #192]
    ldp     x26, x27, [sp, #208]
    ldp     x28, x29, [sp, #224]
    ldr     x30, [sp, #240]
    add     sp, sp, #FRAME_SIZE
    eret

// A synchronous exception (data or instruction abort, undefined instruction, alignment fault)
// ends the run: startup.cpp reports the syndrome and exits with failure.
synchronous_exception_entry:
    mrs     x0, esr_el1
    mrs     x1, elr_el1
    mrs     x2, far_el1
    b       synchronous_exception_report

unexpected_exception_entry:
    mrs     x0, esr_el1
    mrs     x1, elr_el1
    b       unexpected_exception_report
