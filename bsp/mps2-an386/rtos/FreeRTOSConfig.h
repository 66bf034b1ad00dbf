/* FreeRTOS configuration of the mps2 control images (bsp/mps2-an386/rtos/, docs/target.md
 * "FreeRTOS images"). Static allocation only: the kernel links no heap (no heap_N.c is
 * compiled, and the ELF check refuses malloc). The control tick is SysTick at priority 0, above
 * configMAX_SYSCALL_INTERRUPT_PRIORITY: the kernel never masks it and it never calls the
 * kernel. The kernel's own tick runs on CMSDK timer 0 at the lowest priority. */
#ifndef FREERTOS_CONFIG_H
#define FREERTOS_CONFIG_H

#include <stdint.h>

/* Hooks the image defines (rtos_main.cpp), callable from the kernel's C. */
#ifdef __cplusplus
extern "C" {
#endif
void rths_rtos_start_run_time_clock(void);
uint32_t rths_rtos_run_time_counter(void);
void rths_rtos_assert_failed(const char* file, int line);
#ifdef __cplusplus
}
#endif

/* 25 MHz: the MPS2's SYSCLK (core, SysTick and the APB timers). */
#define configCPU_CLOCK_HZ                      25000000UL
#define configTICK_RATE_HZ                      1000
#define configUSE_PREEMPTION                    1
#define configUSE_TIME_SLICING                  1
#define configUSE_PORT_OPTIMISED_TASK_SELECTION 1
#define configUSE_TICKLESS_IDLE                 0
#define configMAX_PRIORITIES                    6
#define configMINIMAL_STACK_SIZE                128
#define configMAX_TASK_NAME_LEN                 12
#define configTICK_TYPE_WIDTH_IN_BITS           TICK_TYPE_WIDTH_32_BITS
#define configIDLE_SHOULD_YIELD                 1
#define configUSE_TASK_NOTIFICATIONS            1
#define configUSE_MUTEXES                       0
#define configUSE_RECURSIVE_MUTEXES             0
#define configUSE_COUNTING_SEMAPHORES           0
#define configQUEUE_REGISTRY_SIZE               0
#define configUSE_QUEUE_SETS                    0
#define configENABLE_BACKWARD_COMPATIBILITY     0
#define configUSE_NEWLIB_REENTRANT              0

/* Memory: static only. */
#define configSUPPORT_STATIC_ALLOCATION         1
#define configSUPPORT_DYNAMIC_ALLOCATION        0
#define configKERNEL_PROVIDED_STATIC_MEMORY     0

/* Hooks: none that run in an interrupt. */
#define configUSE_IDLE_HOOK                     0
#define configUSE_TICK_HOOK                     0
#define configCHECK_FOR_STACK_OVERFLOW          2
#define configUSE_MALLOC_FAILED_HOOK            0
#define configUSE_DAEMON_TASK_STARTUP_HOOK      0

/* Run-time statistics (CPU load per task) on the free-running CMSDK timer 1 (25 MHz). */
#define configGENERATE_RUN_TIME_STATS           1
#define configRUN_TIME_COUNTER_TYPE             uint32_t
#define configUSE_TRACE_FACILITY                1
#define configUSE_STATS_FORMATTING_FUNCTIONS    0
#define portCONFIGURE_TIMER_FOR_RUN_TIME_STATS() rths_rtos_start_run_time_clock()
#define portGET_RUN_TIME_COUNTER_VALUE()         rths_rtos_run_time_counter()

/* No software timers, no co-routines. */
#define configUSE_TIMERS                        0
#define configUSE_CO_ROUTINES                   0

/* Interrupt priorities (8-bit values; a part implements the top 3 or 4 bits, so multiples of
 * 0x20 mean the same on every M4/M7). The kernel (PendSV, its tick) runs at the
 * lowest, 0xE0; kernel-aware interrupts may use 0xA0..0xE0 (they may call ...FromISR); the
 * control tick runs at 0x00, which BASEPRI = 0xA0 never masks. */
#define configKERNEL_INTERRUPT_PRIORITY         0xE0
#define configMAX_SYSCALL_INTERRUPT_PRIORITY    0xA0
#define RTHS_CONTROL_TICK_PRIORITY              0x00

/* A failed assertion reports where and stops the image (bsp/mps2-an386/rtos/rtos_main.cpp). */
#define configASSERT(condition) \
  do { if (!(condition)) rths_rtos_assert_failed(__FILE__, __LINE__); } while (0)

#define INCLUDE_vTaskDelay                      1
#define INCLUDE_vTaskDelayUntil                 1
#define INCLUDE_vTaskSuspend                    1
#define INCLUDE_uxTaskGetStackHighWaterMark     1
#define INCLUDE_xTaskGetIdleTaskHandle          1
#define INCLUDE_xTaskGetSchedulerState          1
#define INCLUDE_vTaskDelete                     0
#define INCLUDE_uxTaskPriorityGet               0
#define INCLUDE_vTaskPrioritySet                0

#endif /* FREERTOS_CONFIG_H */
