/*
 * hal_stm32f4.h - internals shared by the files of the STM32F4 port.
 */
#ifndef HAL_STM32F4_H
#define HAL_STM32F4_H

#include <stdbool.h>

/* bxCAN1 at 1 Mbit/s, accept-all filter into FIFO 0; false if the
 * controller does not leave initialisation mode (no bus idle seen). */
bool bxcan_init(void);

void CAN1_RX0_IRQHandler(void);
void TIM6_DAC_IRQHandler(void);

#endif /* HAL_STM32F4_H */
