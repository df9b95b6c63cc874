/* ARM semihosting (the host debugger or qemu -semihosting performs the call): text output and
   exit. Only for test and measurement builds: on a board without a debugger attached a
   semihosting call stops the core. */
#ifndef SEMIHOST_H_
#define SEMIHOST_H_

static inline int sh_call(int op, const void *arg)
{
    register int r0 __asm("r0") = op;
    register const void *r1 __asm("r1") = arg;
    __asm volatile("bkpt 0xab" : "+r"(r0) : "r"(r1) : "memory");
    return r0;
}

/* Writes a NUL-terminated string to the host's stdout. */
static inline void sh_write0(const char *s) { sh_call(0x04, s); }

/* Ends the program (qemu exits with this status). */
static inline void sh_exit(int status)
{
    const unsigned args[2] = {0x20026u /* ADP_Stopped_ApplicationExit */, (unsigned)status};
    for (;;) sh_call(0x20 /* SYS_EXIT_EXTENDED */, args);
}

#endif
