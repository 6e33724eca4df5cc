# One reason a service refused input samples for, and how many (InputRate.rejected split).
string<=32 reason
uint64 count
