/* The fmi2CallbackLogger of the reliability harness. FMI 2.0 declares the logger C-variadic
 * (stable Rust cannot define one), so this file formats the message exactly as a C master
 * would (vsnprintf with the FMU's format string) and hands the raw format and the result to
 * Rust through a plain function. A message longer than the stack buffer is formatted on the
 * heap, so nothing the FMU logs is truncated. */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>

extern void reliability_record_log(void *env, const char *instance, int status,
                                   const char *category, const char *format,
                                   const char *formatted);

void reliability_c_logger(void *env, const char *instance, int status,
                          const char *category, const char *message, ...) {
    char stack_buffer[4096];
    char *heap_buffer = NULL;
    const char *text = stack_buffer;
    va_list ap;
    va_list again;
    int n;

    if (message == NULL) {
        reliability_record_log(env, instance, status, category, NULL, NULL);
        return;
    }
    va_start(ap, message);
    va_copy(again, ap);
    n = vsnprintf(stack_buffer, sizeof stack_buffer, message, ap);
    va_end(ap);
    if (n < 0) {
        text = message;
    } else if ((size_t)n >= sizeof stack_buffer) {
        heap_buffer = (char *)malloc((size_t)n + 1);
        if (heap_buffer != NULL) {
            vsnprintf(heap_buffer, (size_t)n + 1, message, again);
            text = heap_buffer;
        }
    }
    va_end(again);
    reliability_record_log(env, instance, status, category, message, text);
    free(heap_buffer);
}
