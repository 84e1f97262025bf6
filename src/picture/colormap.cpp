// SPDX-License-Identifier: MIT
// PENDING: placeholder until implemented
