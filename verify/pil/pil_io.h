/* Output of the processor-in-the-loop program: semihosting on the target, stdio on the host. */
#ifndef PIL_IO_H
#define PIL_IO_H
void pil_write(const char *text);
void pil_exit(int code);
#endif
