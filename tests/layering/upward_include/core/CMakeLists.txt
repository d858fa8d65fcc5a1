set(FIELDCAL_PUBLIC_HEADERS
  model/fit.h)
